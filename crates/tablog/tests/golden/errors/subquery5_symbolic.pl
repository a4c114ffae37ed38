% differs from ProbLog 2.3: ProbLog's "symbolic" semiring gives the probability as a formula text; tablog computes numbers only and says so
0.5::a.
p(P) :- subquery(a, P, [], "symbolic", "sdd").
query(p(_)).
