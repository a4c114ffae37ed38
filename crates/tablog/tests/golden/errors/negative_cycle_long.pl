0.5::x.
p :- x, \+ q.
q :- r.
r :- p.
query(p).
