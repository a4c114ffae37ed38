% task: lfi ad_over_full.ev -s 1
% One tunable head beside a fixed one is not normalised (ProbLog's rule): e0 learns 1.0 and the
% AD's weights sum to 1.1. The second example meets only e1(1), so ProbLog's grounding of it
% has no e0(1) to compete with: it keeps counting for f (0.5), though the union of all
% examples has e0(1) and there P(e1(1)) would be 0.
d(1).
t(_)::e0(X); 0.1::e1(X) :- d(X).
t(_)::f.
