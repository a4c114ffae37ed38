a(X) :- X > 1.
query(a(_)).
