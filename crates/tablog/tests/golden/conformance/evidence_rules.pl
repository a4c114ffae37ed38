0.5::c(1). 0.5::c(2). 0.5::c(3).
:- use_module(library(lists)).
heads(N) :- c(N).
evidence(heads(X), true) :- member(X, [1, 2]).
any :- c(_).
query(c(3)).
query(any).
