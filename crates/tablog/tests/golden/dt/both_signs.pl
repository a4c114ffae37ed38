% differs from ProbLog 2.3: with utilities on both q and \+q, problog dt counts each twice (d = 0 scores 6.0 there); tablog counts each once
% task: dt
0.4::p.
?::d.
q :- p, d.
utility(\+q, 3).
utility(q, 1).
utility(d, 0.5).
