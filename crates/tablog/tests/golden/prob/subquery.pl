0.3::a. 0.4::b.
c :- a ; b.
q(P) :- subquery(c, P).
q2(P) :- subquery(a, P, [b]).
q3(X, P) :- subquery(r(X), P).
0.2::r(1). 0.7::r(2).
query(q(_)). query(q2(_)). query(q3(_, _)).
