% Tabled answers whose arguments are atoms and integers: negative ones, ones too large to
% pack into a table's u64 (2^40 with three arguments), and a table whose later answers stop
% packing (a float, a compound). Consumers unify with packed answers directly; every
% probability here must be the same as by decoding the answers' keys.
% Expected values: ProbLog 2.3 (`problog FILE`) prints the same numbers.
0.6::e(-3, a, 1).
0.7::e(a, -1099511627776, 2).
0.5::e(-1099511627776, b, 3).
0.4::e(b, -3, 4).
0.3::e(a, 7, 5).
0.8::e(7, b, 6).
path(X, Y, [W]) :- e(X, Y, W).
path(X, Y, [W|Ws]) :- e(X, Z, W), path(Z, Y, Ws).
r(X, Y) :- e(X, Y, _).
r(X, Y) :- e(X, Z, _), r(Z, Y).
0.9::f(1).
0.2::f(2.5).
0.3::f(g(1)).
0.4::f(-9223372036854775807).
h(X) :- f(X).
h(X) :- h(Y), Y == 1, X = 1.
k(X, Y) :- h(X), h(Y), X \== Y.
query(r(-3, -3)).
query(r(a, X)).
query(r(X, b)).
query(path(-3, b, [1, 2, 3])).
query(h(X)).
query(k(1, X)).
