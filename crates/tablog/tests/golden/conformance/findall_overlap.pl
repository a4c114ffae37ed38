% findall over probabilistic proofs where one element has several proofs.
0.5::a. 0.4::b. 0.3::c.
item(1) :- a.
item(1) :- b.
item(2) :- c.
item(2) :- a.
coll(L) :- findall(X, item(X), L).
query(coll(_)).
