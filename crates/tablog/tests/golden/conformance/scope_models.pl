:- use_module(library(scope)).
0.4::s1:rain.
s1:wet :- s1:rain.
0.7::s2:rain.
s2:wet :- s2:rain.
both :- s1:wet, s2:wet.
query(s1:wet).
query(s2:wet).
query(both).
