% differs from ProbLog 2.3: the variable numbers of these non-ground answers follow ProbLog's engine-internal allocation (ProbLog: q(X2,X2) d(X3,X4,X3,X4) g(f(X5,X6),X7) j(X3) k(X4) l(X6,X5) n(X3)); the answers are the same up to renaming
q(X, X).
d(X, Y, X, Y).
g(f(_, _), _).
b(_, _).
c(x, _, _).
j(X) :- b(X, _).
k(Y) :- b(_, Y).
l(X, Y) :- j(X), j(Y).
n(X) :- c(x, X, _).
query(q(_, _)). query(d(_, _, _, _)). query(g(_, _)). query(j(_)). query(k(_)). query(l(_, _)). query(n(_)).
