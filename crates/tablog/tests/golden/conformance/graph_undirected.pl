% Undirected graph, paths avoiding revisits via a visited list.
:- use_module(library(lists)).
0.8::e(a, b). 0.7::e(b, c). 0.6::e(a, c). 0.5::e(c, d). 0.9::e(b, d).
conn(X, Y) :- e(X, Y).
conn(X, Y) :- e(Y, X).

walk(X, X, _).
walk(X, Y, Seen) :- conn(X, Z), \+ member(Z, Seen), walk(Z, Y, [Z|Seen]).
reach(X, Y) :- walk(X, Y, [X]).

query(reach(a, d)).
query(reach(d, a)).
query(reach(a, a)).
