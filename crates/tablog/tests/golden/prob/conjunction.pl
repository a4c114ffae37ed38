0.3::a. 0.6::b.
c :- a, b.
query(c).
