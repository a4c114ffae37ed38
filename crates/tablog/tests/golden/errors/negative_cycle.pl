0.5::x.
a :- \+b.
b :- \+a.
query(a).
