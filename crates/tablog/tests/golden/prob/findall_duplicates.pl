:- use_module(library(lists)).
p(a). p(a). p(b).
q1(L) :- findall(X, member(X, [a,a,b]), L).
q2(L) :- findall(X, p(X), L).
r(X) :- member(X, [a,a]).
q3(L) :- findall(X, r(X), L).
q4(N) :- findall(X, member(X, [c,c,c]), L), length(L, N).
q5(L) :- all(X, member(X, [a,a,b]), L).
query(q1(_)). query(q2(_)). query(q3(_)). query(q4(_)). query(q5(_)).
