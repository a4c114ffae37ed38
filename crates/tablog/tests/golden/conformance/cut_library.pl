% library(cut): indexed soft cut, the first matching rule by index wins.
:- use_module(library(cut)).
0.3::fast. 0.6::cheap.
choose(1, train) :- fast.
choose(2, bus) :- cheap.
choose(3, walk).
transport(T) :- cut(choose(T)).
query(transport(_)).
