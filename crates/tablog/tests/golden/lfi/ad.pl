% task: lfi ad.ev -s 1
% A propositional tunable AD, normalised (the default).
t(_)::a; t(_)::b.
