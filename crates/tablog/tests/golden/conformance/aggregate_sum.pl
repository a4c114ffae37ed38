% Head aggregates: the expected number of working machines.
:- use_module(library(aggregate)).
0.9::works(m1). 0.8::works(m2). 0.5::works(m3).
cost(m1, 3). cost(m2, 5). cost(m3, 2).
machine(m1). machine(m2). machine(m3).
capacity(sum<C>) :- machine(M), works(M), cost(M, C).
cheapest(min<C>) :- machine(M), works(M), cost(M, C).

query(capacity(_)).
query(cheapest(_)).

