:- use_module(library(lists)).
r(1, X) :- nth1(2, [a, b, c], X).
r(2, X) :- nth0(0, [a, b, c], X).
r(3, X) :- last([a, b, c], X).
r(4, X) :- reverse([1, 2, 3], X).
r(5, X) :- sum_list([1, 2, 3.5], X).
r(6, X) :- max_list([3, 1, 4], X).
r(7, X) :- min_list([3, 1, 4], X).
r(8, X) :- append([1], [2, 3], X).
r(9, X) :- select(b, [a, b, c], X).
r(11, X) :- list_to_set([a, b, a, c, b], X).
r(12, X) :- subtract([1, 2, 3, 4], [2, 4], X).
r(13, X) :- intersection([1, 2, 3], [2, 3, 4], X).
r(14, X) :- union([1, 2], [2, 3], X).
r(15, X) :- delete([a, b, a, c], a, X).
r(16, X) :- numlist(1, 5, X).
r(17, X) :- flatten([1, [2, [3, 4]], 5], X).
r(18, X) :- findall(P, permutation([1, 2, 3], P), X).
r(19, X) :- memberchk(b, [a, b, c]), X = yes.
r(20, X) :- append(X, [c], [a, b, c]).
query(r(_, _)).
