:- use_module(library(string)).
greet(S) :- concat([hello, ' ', world], S).
parts(L) :- str2lst(abc, L).
joined(S) :- join('-', [a, b, c], S).
query(greet(_)).
query(parts(_)).
query(joined(_)).
