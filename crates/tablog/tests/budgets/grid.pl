% A 28 x 28 grid Bayesian network: exact compilation needs far more than the test budgets, and
% variable elimination tables far beyond its own limit of 2^24 entries.
0.6::x(0,0).
0.7::x(0,J) :- between(1,27,J), J1 is J-1, x(0,J1).
0.3::x(0,J) :- between(1,27,J), J1 is J-1, \+x(0,J1).
0.7::x(I,0) :- between(1,27,I), I1 is I-1, x(I1,0).
0.3::x(I,0) :- between(1,27,I), I1 is I-1, \+x(I1,0).
0.8::x(I,J) :- between(1,27,I), between(1,27,J), I1 is I-1, J1 is J-1, x(I1,J), x(I,J1).
0.4::x(I,J) :- between(1,27,I), between(1,27,J), I1 is I-1, J1 is J-1, x(I1,J), \+x(I,J1).
0.3::x(I,J) :- between(1,27,I), between(1,27,J), I1 is I-1, J1 is J-1, \+x(I1,J), x(I,J1).
0.1::x(I,J) :- between(1,27,I), between(1,27,J), I1 is I-1, J1 is J-1, \+x(I1,J), \+x(I,J1).
evidence(x(0,27), true).
evidence(x(27,0), false).
query(x(27,27)).
query(x(7,7)).
