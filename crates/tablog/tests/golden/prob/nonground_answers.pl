% Deterministic non-ground answers are printed with X<n> names; a query without answers has
% probability 0 (printed with its own variables renamed).
p(X).
q(X, Y) :- Y = f(X).
t(L) :- length(L, 2).
s(X) :- fail.
query(p(_)).
query(q(a, _)).
query(t(_)).
query(s(f(_, _))).
query(s(_)).
