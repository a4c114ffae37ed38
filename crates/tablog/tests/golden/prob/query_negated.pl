0.3::a. 0.4::b.
c :- a ; b.
evidence(\+a).
query(c).
query(\+b).
query(\+d).
d :- fail.
