% task: dt
% Several utilities for one literal: problog dt reads the distinct solutions of utility/2 into
% a dictionary, so the last distinct reward counts. Here the solutions are (r, 2) and (r, -1)
% (the second utility(r, 2) repeats the first), so r is worth -1 and d4 = 0 scores 0.0 (their
% sum, or the last fact, would make d4 = 1 worth 1.5 or 1.0).
?::d4.
0.5::p.
r :- d4, p.
utility(r, 2).
utility(r, -1).
utility(r, 2).
