:- use_module(library(scope)).
0.3::s1:a.
s1:b :- s1:a.
0.6::s2:a.
0.5::s2:b.
c :- s1:b.
d :- [s1, s2]:(a, b).
query(s1:a). query(s1:b). query(c). query(s2:a). query(s1:_). query(_:a). query(d).
