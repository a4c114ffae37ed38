% library(assert): facts removed and added while grounding, seen by later calls.
:- use_module(library(assert)).
stock(apple). stock(pear). stock(plum).
sell(X, L) :- retract(stock(X)), findall(Y, stock(Y), L).
restock(L) :- assertz(stock(fig)), findall(Y, stock(Y), L).
clear(L) :- retractall(stock(_)), findall(Y, stock(Y), L).
query(sell(pear, _)).
query(restock(_)).
