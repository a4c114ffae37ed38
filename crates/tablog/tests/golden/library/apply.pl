:- use_module(library(apply)).
:- use_module(library(lists)).
0.3::good(a). 0.6::good(b). good(c).
inc(X, Y) :- Y is X + 1.
add(X, A0, A) :- A is A0 + X.
q1(L) :- include(good, [a,b,c], L).
q2(L) :- exclude(good, [a,b,c], L).
q3(I, E) :- partition(good, [a,b,c], I, E).
q4(L) :- maplist(inc, [1,2,3], L).
q5(S) :- foldl(add, [1,2,3], 0, S).
q6 :- maplist(good, [a,c]).
q7(L) :- maplist(plus(2), [1,2], L).
query(q1(_)). query(q2(_)). query(q3(_,_)). query(q4(_)). query(q5(_)). query(q6). query(q7(_)).
sum3(X, Y, A0, A) :- A is A0 + X * Y.
q8(S) :- foldl(sum3, [1,2], [3,4], 0, S).
q9(L) :- scanl(add, [1,2,3], 0, L).
q10(L) :- maplist(good, L0), L0 = [], L = L0.
query(q8(_)). query(q9(_)).
