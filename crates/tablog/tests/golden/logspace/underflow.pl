% differs from ProbLog 2.3: ProbLog prints 0 for all_heads, also with --logspace (the value underflows f64); tablog's log-space value is exact, ln(2^-2000)
% task: prob logspace
% 2000 independent fair coins, all heads: P = 2^-2000 ≈ 8.7098098e-603, below f64's range.
0.5::heads(I) :- between(1, 2000, I).
all_from(I) :- I > 2000.
all_from(I) :- I =< 2000, heads(I), J is I + 1, all_from(J).
all_heads :- all_from(1).
query(all_heads).
query(heads(7)).
