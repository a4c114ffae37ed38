% differs from ProbLog 2.3: problog mpe reports UnsatisfiableError; tablog names the impossible evidence (InconsistentEvidenceError, as for tablog prob)
% task: mpe
0.3::a.
evidence(a).
evidence(a, false).
query(a).
