:- use_module(library(string)).
q1(S) :- concat([ab, cd, 1], S).
q2(S) :- join('-', [a, b, c], S).
q3(L) :- str2lst(abc, L).
q4(S) :- lst2str([a,b], S).
q5(I) :- str2int(x42, I) ; I = 0.
query(q1(_)). query(q2(_)). query(q3(_)). query(q4(_)).
