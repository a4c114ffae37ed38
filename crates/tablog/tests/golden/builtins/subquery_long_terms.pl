% A subquery runs on its own engine, whose table keys number long ground subterms (the lists
% here) in their own way: an answer copied back must be the sub-engine's term, not whatever
% the caller's key of the same number is (it once came back as `r(X3)`).
% ProbLog 2.3: q([y1, y2, y3, y4, y5, y6, y7, y8],0.5): 1
:- use_module(library(lists)).
0.5::c.
big([x1,x2,x3,x4,x5,x6,x7,x8]).
other([y1,y2,y3,y4,y5,y6,y7,y8]).
r(L) :- c, other(L).
q(L2, P) :- big(B), length(B, _), subquery(r(L2), P).
query(q(_, _)).
