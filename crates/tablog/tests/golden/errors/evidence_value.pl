% differs from ProbLog 2.3: ProbLog 2.3 silently accepts evidence values other than true/false; tablog rejects them
0.5::a.
evidence(a, maybe).
query(a).
