% differs from ProbLog 2.3: these run where ProbLog 2.3's library fails: nth1/3 with an unbound index (instantiation error), sumlist/2 (missing), max_member/2 and min_member/2 (loop)
:- use_module(library(lists)).
q1(I) :- nth1(I, [a, b, c], c).
q2(S) :- sumlist([1, 2, 3.5], S).
q3(M) :- max_member(M, [3, b, f(x), 1]).
q4(L) :- append([[1], [2, 3], []], L).
query(q1(_)). query(q2(_)). query(q3(_)). query(q4(_)).
