:- use_module(library(scope)).
0.3::m1:cause.
0.6::m2:cause.
m1:effect :- m1:cause.
m2:effect :- m2:cause.
either :- m1:effect.
either :- m2:effect.
query(m1:effect).
query(m2:effect).
query(either).
