:- use_module(library(lists)).
t(1) :- append([a], [b], [a,b]).
t(2) :- reverse([1,2,3], [3,2,1]).
t(3) :- nth1(2, [a,b,c], b).
t(4) :- last([1,2,3], 3).
t(5) :- sum_list([1,2,3], 6).
t(6) :- max_list([1,5,3], 5).
t(7) :- select(b, [a,b,c], [a,c]).
t(8) :- numlist(1, 3, [1,2,3]).
t(9) :- subtract([a,b,c], [b], [a,c]).
t(10) :- list_to_set([a,b,a], [a,b]).
query(t(_)).
