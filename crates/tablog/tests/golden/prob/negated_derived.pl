0.4::a. 0.5::b.
c :- a, b.
d :- \+c.
query(d).
