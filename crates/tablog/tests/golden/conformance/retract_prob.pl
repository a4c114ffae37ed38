:- use_module(library(assert)).
0.4::rain.
0.7::wind.
cause(rain). cause(wind).
storm :- cause(C), call(C).
calm_down :- retract(cause(wind)), \+ storm.
query(storm).
query(calm_down).
