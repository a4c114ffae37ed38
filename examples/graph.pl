% A cyclic probabilistic graph: which nodes can reach which, when every edge is only
% present with some probability.
%
% Shows: positive recursion through cycles (the edges form loops), tabling of left- and
% right-recursive definitions, non-ground queries (every ground answer is reported), and a
% query conditioned on evidence.
%
%   tablog examples/graph.pl

0.6::edge(a, b).
0.5::edge(b, c).
0.7::edge(c, a).
0.4::edge(c, d).
0.3::edge(b, d).
0.8::edge(d, b).

path(X, Y) :- edge(X, Y).
path(X, Y) :- edge(X, Z), path(Z, Y).

reachable_from_a(Y) :- path(a, Y).

evidence(path(d, a), true).
query(reachable_from_a(Y)).
