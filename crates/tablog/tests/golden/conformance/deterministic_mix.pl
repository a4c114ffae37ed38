% Deterministic rules mixed with probabilistic facts; certain and impossible queries.
parent(ann, bob). parent(bob, cid). parent(cid, dan).
ancestor(X, Y) :- parent(X, Y).
ancestor(X, Y) :- parent(X, Z), ancestor(Z, Y).
0.9::alive(P) :- parent(_, P).
lineage(X) :- ancestor(ann, X), alive(X).
query(ancestor(ann, _)).
query(lineage(_)).
query(ancestor(dan, _)).
