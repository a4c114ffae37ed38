:- unknown(fail).
0.5::a.
b :- a, undefined_thing.
c :- a.
c :- missing(1).
query(b). query(c).
