% differs from ProbLog 2.3: ProbLog 2.3 silently accepts an annotated disjunction whose mass exceeds 1 (a reference gap); tablog rejects it
0.6::a; 0.6::b.
query(a).
