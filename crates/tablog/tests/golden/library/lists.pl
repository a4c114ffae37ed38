:- use_module(library(lists)).
q1(X) :- nth0(I, [a,b,c], X), I > 0.
q3(L) :- numlist(5, 3, L).
q4(L) :- numlist(3, 3, L).
q7(L) :- flatten([1,[2,[3,4]],[],5], L).
q9(S) :- sum_list([], S).
q10(R) :- delete([a,b,a,c], a, R).
q11(R) :- subtract([1,2,3,4], [2,4], R).
q12(S) :- list_to_set([a,b,a,c,b], S).
q13(L) :- last([1,2,3], L).
q14(P) :- permutation([1,2,3], P).
q15(X) :- select(X, [1,2,3], [1,3]).
q16(L) :- reverse([1,2,3], L).
q17(X,Y) :- nextto(X, Y, [1,2,3]).
q18(R) :- selectchk(b, [a,b,c,b], R).
q20 :- is_set([a,b]).
q21(L) :- sub_list([a,b,c], B, 2, A, L).
query(q1(_)).  query(q3(_)). query(q4(_)). 
query(q7(_)).  query(q9(_)). query(q10(_)). query(q11(_)). query(q12(_)).
query(q13(_)). query(q14(_)). query(q15(_)). query(q16(_)). query(q17(_,_)). query(q18(_)). query(q20).
q23(X) :- nth0(1, [a,b,c], X, R), R = [a,c].
q25(L) :- max_list([1,3.0,2], L).
q26(L) :- min_list([4,1,2], L).
q27 :- memberchk(b, [a,b,b]).
q28(P) :- prefix(P, [1,2]).
q29(L) :- intersection([a,b,c],[c,a],L).
q30(L) :- union([a,b],[b,c],L).
q31 :- subset([a],[b,a]).
 query(q23(_)).  query(q25(_)). query(q26(_)). query(q27). query(q28(_)). query(q29(_)). query(q30(_)). query(q31).
q40(X) :- member(X, [c, a]).
q41(L) :- append(X, Y, [1, 2]), L = X-Y.
q42(N) :- length([a, b], N).
query(q40(_)). query(q41(_)).
