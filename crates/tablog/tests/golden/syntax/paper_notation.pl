% differs from ProbLog 2.3: ProbLog 2.3 does not accept the paper's notation; the values equal those of the same program written with :- and \=
0.5::a.
b ← a.
c(X) ← d(X), X ≠ 2.
d(1). d(2).
query(b). query(c(1)). query(c(2)).
