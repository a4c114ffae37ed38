% Higher-order goals over probabilistic predicates.
:- use_module(library(apply)).
:- use_module(library(lists)).
0.9::works(a). 0.8::works(b). 0.7::works(c).
0.5::fast(a). 0.5::fast(b). 0.5::fast(c).
team([a, b, c]).
all_work :- team(T), maplist(works, T).
some_fast :- team(T), member(X, T), call(fast, X).
fast_workers(L) :- team(T), include(fast, T, L).
query(all_work).
query(some_fast).
query(fast_workers(_)).
