p(X) :- q(X).
q(1).
q(_).
query(p(_)).
