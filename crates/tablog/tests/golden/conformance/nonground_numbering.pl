% Non-ground answers named as ProbLog 2.3 names them: its engine numbers a free variable at
% each clause entry and call return, so the same shape can print with other numbers
% (q(X2,X2) for a fact, t(f(X9,g(X8))) through two unifications), one name per numbering
% (v/1 twice), and clause/2 at the top returns the clause's own variables as V_<slot>.
q(X, X).
d(X, Y, X, Y).
g(f(_, _), _).
b(_, _).
c(x, _, _).
j(X) :- b(X, _).
k(Y) :- b(_, Y).
l(X, Y) :- j(X), j(Y).
n(X) :- c(x, X, _).
p(X, Y) :- r(X, Z), s(Z, Y).
r(a, _).
s(_, b).
t(X) :- X = f(_, Y), Y = g(_).
u(X, Y) :- d(X, Y, _, _).
v(_).
v(X) :- X = _.
w(X) :- \+ r(b, X).
z(A, B) :- A = B.
e(L) :- L = [_, _|_].
h(X) :- X is 1 + 2 ; true.
query(q(_, _)). query(d(_, _, _, _)). query(g(_, _)). query(j(_)). query(k(_)).
query(l(_, _)). query(n(_)). query(t(_)). query(u(_, _)). query(v(_)). query(w(_)).
query(z(_, _)). query(e(_)). query(h(_)). query(X = f(_)).
query(clause(p(_, _), _)). query(clause(d(_, _, _, _), _)).
