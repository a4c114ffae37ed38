% differs from ProbLog 2.3: ProbLog has no gcd/2 (tablog's extension); the gcd is taken on magnitudes, so the smallest integer works
g(min_6, X) :- M is -9223372036854775807 - 1, X is gcd(M, 6).
g(neg, X) :- X is gcd(-12, 18).
query(g(_, _)).
