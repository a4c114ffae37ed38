% Answers through a choice of probability 0 are reported with 0, as ProbLog 2.3 reports them
% (a fact, a head of an annotated disjunction, a probabilistic rule, and what depends on them).
0.0::p(a).
p(b).
0.0::q(a); 0.5::q(b).
0.0::s(X) :- dom(X).
dom(c).
r(X) :- p(X).
t :- q(a).
query(p(_)). query(q(_)). query(s(_)). query(r(_)). query(t).
