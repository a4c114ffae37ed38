% The occurs check also holds when a clause head is unified with a call: q(Y, f(Y)) against
% q(X, X) would bind Y to f(Y). ProbLog 2.3: `OccursCheck: Infinite unification`.
q(X, X).
p :- q(Y, f(Y)).
query(p).
