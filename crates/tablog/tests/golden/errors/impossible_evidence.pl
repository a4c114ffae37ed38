0.5::a.
b :- a, fail.
evidence(b).
query(a).
