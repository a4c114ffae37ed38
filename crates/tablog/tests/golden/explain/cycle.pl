% task: explain
% Reachability over a cycle: the proofs of path(a, c) are the simple paths to c. The values
% agree with problog explain; its second proof reads `\+edge(a,c), edge(a,b), edge(b,c)`
% (the disjoint piece its search adds), ours the minimal proof `edge(a,b), edge(b,c)`.
0.6::edge(a, b).
0.5::edge(b, c).
0.4::edge(a, c).
0.7::edge(c, a).
path(X, Y) :- edge(X, Y).
path(X, Y) :- edge(X, Z), path(Z, Y).
query(path(a, c)).
query(path(c, b)).
