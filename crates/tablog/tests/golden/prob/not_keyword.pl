0.3::a.
b :- not(a).
c :- not a.
query(b). query(c).
