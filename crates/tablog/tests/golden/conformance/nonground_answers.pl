% Non-ground answers of deterministic goals: ProbLog names the free variables X<n>.
a(_).
b(_, _).
c(x, _, _).
e(f(_)).
h(X) :- a(X).
i(X, Y) :- b(X, Y).
m(f(X)) :- a(X).
q(X, X).
query(a(_)). query(b(_, _)). query(c(_, _, _)). query(e(_)).
query(h(_)). query(i(_, _)). query(m(_)). query(q(a, _)).
