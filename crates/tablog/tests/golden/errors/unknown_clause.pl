0.5::a.
b :- a, c.
query(b).
