:- use_module(library(lists)).
0.5::pick(X) :- member(X, [a,b,c]).
any :- member(X, [a,c]), pick(X).
query(any).
