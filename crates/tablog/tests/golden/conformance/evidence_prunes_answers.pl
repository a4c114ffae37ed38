% Answers of non-ground queries that the evidence rules out are not reported.
person(ann). person(bob). person(cid).
0.3::stress(P) :- person(P).
0.2::influence(ann, bob). 0.2::influence(bob, cid).
smokes(X) :- stress(X).
smokes(Y) :- influence(X, Y), smokes(X).
calm(X) :- person(X), \+ smokes(X).
evidence(smokes(bob), false).
evidence(stress(cid)).
query(stress(_)).
query(smokes(_)).
query(calm(_)).
query(influence(_, _)).
