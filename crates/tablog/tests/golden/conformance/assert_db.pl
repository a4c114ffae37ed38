:- use_module(library(assert)).
0.5::coin.
fact(1).
add(X) :- assertz(fact(X)).
go :- add(2), fact(2).
query(go).
