0.5::a.
b :- a, fail.
query(b).
