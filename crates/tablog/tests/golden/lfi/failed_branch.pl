% task: lfi failed_branch.ev -s 1
% ProbLog grounds each example on its own and counts every fact its grounding met: path(a,a)
% has no derivation, but grounding it tries edge(a,b), edge(a,c) and edge(c,b), so the second
% example adds (p, 1) to each of their counts. The fixed point is the same, the path to it
% (38 iterations) and where EM stops are not.
t(_)::edge(a,b).
t(_)::edge(a,c).
t(_)::edge(c,b).
path(X,Y) :- edge(X,Y).
path(X,Y) :- edge(X,Z), path(Z,Y).
