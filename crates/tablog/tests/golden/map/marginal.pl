% task: map marginal
0.6::a.
0.3::b.
0.5::c.
x :- a, b.
x :- c.
evidence(x).
query(a).
query(b).
query(c).
