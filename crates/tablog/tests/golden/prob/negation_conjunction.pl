0.5::a. 0.5::b.
c :- \+ (a, b).
query(c).
