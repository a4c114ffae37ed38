% A negation that would close a cycle is never reached once the evidence is applied: ProbLog
% grounds the evidence first, and `a` false cuts `q :- a, \+q` before `\+q` is called, so q is
% simply false (ProbLog 2.3: q: 0). Without the evidence this program is a NegativeCycle.
0.5::a.
0.4::b.
q :- a, \+q.
r :- b.
r :- a, q.
evidence(a, false).
query(q).
query(r).
