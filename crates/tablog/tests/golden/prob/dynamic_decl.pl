% differs from ProbLog 2.3: ProbLog 2.3 does not parse `dynamic` as a prefix operator; the value is the one ProbLog gives for `:- dynamic(extra/1).`
:- dynamic extra/1.
0.5::a.
b :- extra(_).
b :- a.
query(b).
