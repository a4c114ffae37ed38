% differs from ProbLog 2.3: problog map scores the sum of per-query marginals; tablog the joint assignment's conditional probability
% task: map
% `b :- a.` copies the fact a: querying b assigns a.
0.3::a.
0.8::c.
b :- a.
d :- b, c.
evidence(d, false).
query(b).
query(c).
