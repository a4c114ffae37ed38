% differs from ProbLog 2.3: ProbLog crashes with an AttributeError on a semiring name it does not know; tablog names the ones it accepts
0.5::a.
p(P) :- subquery(a, P, [], "probability", "sdd").
query(p(_)).
