P::a :- P is 1/4.
query(a).
