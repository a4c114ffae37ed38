0.5::a. 0.5::b.
c :- a. c :- b.
evidence(c).
query(c). query(a).
