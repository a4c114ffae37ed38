0.3::a. 0.4::b.
c :- a. c :- b.
evidence(c).
query(a). query(b).
