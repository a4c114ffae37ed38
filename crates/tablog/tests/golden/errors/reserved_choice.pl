% differs from ProbLog 2.3: ProbLog has no '$choice'/5; tablog reserves it for the choice goal lowering writes for an annotated clause, which a program may not write
q :- '$choice'(a, 0, [0.5], [], p).
query(q).
