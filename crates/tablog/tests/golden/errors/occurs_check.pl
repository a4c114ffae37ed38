% Unifying a variable with a term that contains it would build a cyclic term: ProbLog 2.3
% stops with `OccursCheck: Infinite unification.`, and so does tablog (a clear error, not a
% stack overflow).
0.5::a.
p :- a, X = f(X), Y = f(Y), X == Y.
query(p).
