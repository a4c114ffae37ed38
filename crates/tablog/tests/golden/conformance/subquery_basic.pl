0.3::a. 0.6::b.
c :- a.
c :- b.
res(P) :- subquery(c, P).
res2(P) :- subquery(a, P, [b]).
big :- subquery(c, P), P > 0.5.
query(res(_)).
query(res2(_)).
query(big).
