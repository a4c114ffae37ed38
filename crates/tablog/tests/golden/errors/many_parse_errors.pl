a :- .
b(.
0.5::c.
d :- ( e.
query(c).
