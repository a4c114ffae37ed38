% task: dt
% Two optimal strategies: d0 or d1 (either makes x possible; both cost 5). problog dt meets d1
% first (through the first utility, y) and keeps the first optimum of its enumeration, the
% smallest in that order: d1 = 0, d0 = 1.
?::d0.
?::d1.
0.5::p.
y :- d1, p.
x :- d0, p.
x :- d1, p.
both :- d0, d1.
utility(y, 0).
utility(x, 2).
utility(both, -5).
