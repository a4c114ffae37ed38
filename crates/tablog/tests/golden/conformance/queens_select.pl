% Draw two balls without replacement from an urn (select_uniform).
:- use_module(library(lists)).
draw(B1, B2) :- select_uniform(1, [red, red, blue], B1, Rest), select_uniform(2, Rest, B2, _).
same :- draw(X, X).
query(draw(_, _)).
query(same).
