:- unknown(fail).
0.5::a.
p :- a, missing.
p :- a, \+ gone.
query(p).
