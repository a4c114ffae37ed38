% task: mpe
% Without queries the world's probabilistic facts are printed.
0.3::a.
0.6::b.
0.45::c.
d :- a, \+b.
d :- c.
evidence(d).
