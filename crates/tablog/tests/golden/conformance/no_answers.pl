% Queries without answers are reported with the query term and probability 0 (a derivation needing a and \+a is none).
p(1) :- fail.
r(a, b) :- fail.
s(X, Y) :- X = 1, fail.
0.5::t(1).
u(X) :- t(X), \+ t(X).
query(p(_)).
query(r(a, _)).
query(r(_, _)).
query(s(_, _)).
query(u(_)).
query(r(_, f(_))).
