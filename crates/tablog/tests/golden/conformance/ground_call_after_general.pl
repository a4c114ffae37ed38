% differs from ProbLog 2.3: ProbLog answers the ground call p0(b) of the second query from the cache of the general call p0(_) that the first query completed (where \+ d(V) floundered); tablog answers each call from its own derivations: p0(b) holds since d(b) is false
0.1::x.
d(a).
p0(V) :- \+ d(V).
0.3::p0(b) :- x.
q1(V) :- p0(V), V == b.
q0(V) :- p0(V).
query(q1(_)).
query(q0(b)).
