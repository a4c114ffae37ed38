:- use_module(library(lists)).
0.5::pick(a). 0.5::pick(c). 0.5::pick(b).
picked(S) :- findall(X, pick(X), L), sort(L, S).
query(picked(_)).
