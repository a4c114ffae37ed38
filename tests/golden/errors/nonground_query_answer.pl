% differs from ProbLog 2.3: ProbLog 2.3 prints the non-ground answer p(X2) with probability 1; tablog reports NonGroundQuery, since a non-ground atom has no probability of its own
p(X) :- q(X).
q(1).
q(_).
query(p(_)).
