% differs from ProbLog 2.3: ProbLog 2.3 has no '->'/2 (UnknownClause); the value follows ISO Prolog semantics
n(5).
0.5::big.
0.2::small.
s :- n(X), (X > 3 -> big ; small).
query(s).
