0.3::a. 0.6::b. 0.2::c.
p :- a, \+ b.
p :- c.
q :- \+ p.
r :- q, b.
s :- \+ q, \+ c.
query(p). query(q). query(r). query(s). query(\+ r).
