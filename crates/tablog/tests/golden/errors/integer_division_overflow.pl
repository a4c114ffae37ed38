% differs from ProbLog 2.3: its integers are Python's (unbounded), so the quotient is 9223372036854775808; tablog's are 64-bit and this is an overflow error, not a crash
a :- M is -9223372036854775807 - 1, X is M // -1, X > 0.
query(a).
