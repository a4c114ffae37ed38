0.6::in(x). 0.3::in(y).
:- use_module(library(lists)).
pick(X) :- member(X, [x, y, x]), in(X).
got(L) :- findall(X, pick(X), L).
query(got(_)).
