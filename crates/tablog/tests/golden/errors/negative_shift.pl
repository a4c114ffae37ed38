% A negative shift count is an error, as in Python (ProbLog's arithmetic).
a :- X is 1 << -1, X > 0.
query(a).
