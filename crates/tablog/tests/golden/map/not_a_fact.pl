% task: map
% A query defined by two facts is not a MAP variable.
0.5::a.
0.4::c.
b :- a.
b :- c.
query(b).
