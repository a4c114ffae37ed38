% differs from ProbLog 2.3: problog map sets each query separately to its more probable value (a = b = 1 here, SCORE 1.25 = 0.625 + 0.625); tablog returns the most probable joint assignment and its conditional probability
% task: map
% Two causes of an observed alarm: each alone is the most probable explanation, both
% together is not (although each is more likely true than false given the alarm).
0.4::a.
0.4::b.
alarm :- a.
alarm :- b.
evidence(alarm).
query(a).
query(b).
