% task: map
0.5::a.
b :- a.
query(b).
