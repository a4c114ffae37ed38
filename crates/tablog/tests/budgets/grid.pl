% A 16 x 16 grid Bayesian network: exact compilation needs far more than the test budgets.
0.6::x(0,0).
0.7::x(0,J) :- between(1,15,J), J1 is J-1, x(0,J1).
0.3::x(0,J) :- between(1,15,J), J1 is J-1, \+x(0,J1).
0.7::x(I,0) :- between(1,15,I), I1 is I-1, x(I1,0).
0.3::x(I,0) :- between(1,15,I), I1 is I-1, \+x(I1,0).
0.8::x(I,J) :- between(1,15,I), between(1,15,J), I1 is I-1, J1 is J-1, x(I1,J), x(I,J1).
0.4::x(I,J) :- between(1,15,I), between(1,15,J), I1 is I-1, J1 is J-1, x(I1,J), \+x(I,J1).
0.3::x(I,J) :- between(1,15,I), between(1,15,J), I1 is I-1, J1 is J-1, \+x(I1,J), x(I,J1).
0.1::x(I,J) :- between(1,15,I), between(1,15,J), I1 is I-1, J1 is J-1, \+x(I1,J), \+x(I,J1).
evidence(x(0,15), true).
evidence(x(15,0), false).
query(x(15,15)).
query(x(7,7)).
