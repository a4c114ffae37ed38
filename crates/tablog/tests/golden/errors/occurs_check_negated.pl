% Even under negation or `\=`, a cyclic binding is an error, not a failure (ProbLog 2.3 raises
% `OccursCheck` for `X \= f(X)` and `\+ X = f(X)`).
p :- X \= [a|X].
query(p).
