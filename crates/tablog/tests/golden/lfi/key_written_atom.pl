% task: lfi key_written_atom.ev -s 1
% An atom written in the annotation is part of ProbLog's key (numbers and _ are not), so the
% parameters are named position by position: t(_,a,1)::p(1), t(_,a,2)::p(2).
q(1). q(2).
t(_, a, X)::p(X) :- q(X).
