person(ann). person(bob).
0.3::stress(X) :- person(X).
query(stress(X)) :- person(X).
