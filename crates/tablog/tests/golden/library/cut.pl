:- use_module(library(cut)).
r(1, a, b).
r(2, a, c).
r(3, b, c).
0.4::r(0, X, d) :- X = a.
q1(A, B) :- cut(r(A, B)).
q2(X) :- cut(r(a, X)).
q3(X, I) :- cut(r(X, c), I).
query(q1(_,_)). query(q2(_)). query(q3(_,_)).
