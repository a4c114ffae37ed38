% differs from ProbLog 2.3: problog explain lists disjoint pieces of its search (q :- a, \+b. then q :- a, b, c.; AD heads as choice(N,I,H) with a "none" literal); tablog lists the minimal proofs (q :- a.) with the mass each adds, which still sums to P(q)
% task: explain
0.3::a.
0.6::b.
0.2::c.
q :- a.
q :- b, \+c.
r :- \+q.
0.4::t(1); 0.5::t(2).
u :- t(1).
u :- t(2), a.
w :- \+u.
query(q).
query(r).
query(u).
query(w).
