% differs from ProbLog 2.3: problog explain names the edge facts the same but lists the disjoint pieces of its search; tablog the minimal proofs (paths), with the mass each adds
% task: explain
% Reachability over a cycle: the proofs of path(c) are the simple paths to c.
0.6::edge(a, b).
0.5::edge(b, c).
0.4::edge(a, c).
0.7::edge(c, a).
path(X, Y) :- edge(X, Y).
path(X, Y) :- edge(X, Z), path(Z, Y).
query(path(a, c)).
query(path(c, b)).
