% task: dt local
% problog dt -s local flips the decisions in the order its grounding met them: d2 (through
% r0), d0 (through r3), then d1. Flipping d2 first, then d0, stops at d0 = d2 = 1; in the
% clauses' order (d0 first) it would stop at d0 = 1, d2 = 0 with the same score.
?::d0.
?::d1.
?::d2.
0.9::p0.
0.6::p1.
0.5::p2.
r0 :- d2, p1.
r1 :- d0, p1.
r2 :- d2, p0.
r3 :- \+ d0, d2, p0.
utility(r0, 0).
utility(r3, 1).
utility(d1, -2).
utility(\+ r1, -2).
