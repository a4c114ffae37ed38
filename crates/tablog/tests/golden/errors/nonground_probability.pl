% A probability that is a variable no body binds: ProbLog 2.3 says NonGroundProbabilisticClause too.
X::a.
query(a).
