0.5::a.
0.8::b :- a.
query(b).
