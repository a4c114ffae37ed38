:- use_module(library(lists)).
pick(X) :- select_uniform(id1, [a,b,c], X, _).
pick2(X, R) :- select_weighted(id2, [0.2,0.5,0.3], [a,b,c], X, R).
pick3(X) :- select_weighted(id3, [0.2-a,0.8-b], X, _).
query(pick(_)). query(pick2(_,_)).
