w(2.5).
P::a :- w(P).
query(a).
