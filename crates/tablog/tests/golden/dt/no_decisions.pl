% differs from ProbLog 2.3: without decisions problog dt prints SCORE 0.0; tablog prints the expected utility of the (empty) strategy
% task: dt
0.3::a.
utility(a, 2).
