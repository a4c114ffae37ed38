% task: lfi ad2.ev -s 1 --nonormalize
% Without normalisation ProbLog divides a propositional AD's weights by its number of heads;
% tablog reproduces its estimator.
t(_)::a; t(_)::b.
