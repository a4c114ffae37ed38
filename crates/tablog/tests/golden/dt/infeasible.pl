% differs from ProbLog 2.3: problog dt stops with InconsistentEvidenceError when one strategy makes the evidence impossible; tablog skips that strategy
% task: dt
?::d.
0.5::noise.
obs :- d.
obs :- noise.
evidence(obs).
win :- d, noise.
utility(win, 4).
utility(d, -1).
