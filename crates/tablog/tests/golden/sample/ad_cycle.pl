% differs from ProbLog 2.3: sampled estimates from tablog's seeded stream (problog sample draws another stream); tests/sample.rs asserts they lie within 0.015 of the exact probabilities
% task: sample 20000 7
% An annotated disjunction and reachability over a cyclic graph: each sample is the least
% model of its world.
0.5::start(a); 0.3::start(b).
0.6::edge(a, b).
0.4::edge(b, c).
0.7::edge(c, a).
0.5::edge(b, a).
path(X) :- start(X).
path(Y) :- path(X), edge(X, Y).
none :- \+path(a), \+path(b).
query(path(a)).
query(path(b)).
query(path(c)).
query(none).
