% subquery/5: ProbLog's semiring names that give probabilities ("prob", "logprob"); the evaluator name only picks ProbLog's compiler, tablog uses its own.
0.5::a. 0.4::b.
c :- a. c :- b.
p(P) :- subquery(c, P, [\+ b], "prob", "sdd").
q(P) :- subquery(c, P, [], "logprob", "sdd").
query(p(_)).
query(q(_)).
