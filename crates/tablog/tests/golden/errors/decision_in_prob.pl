?::d.
0.5::a.
b :- d, a.
query(b).
