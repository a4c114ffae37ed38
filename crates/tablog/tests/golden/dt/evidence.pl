% task: dt
% Evidence in a decision problem: the expected utility is conditioned on the observation,
% whose probability itself depends on the decision.
0.3::rain.
?::d.
0.6::obs :- rain.
0.2::obs :- d.
evidence(obs).
win :- rain, d.
utility(win, 10).
utility(d, -1).
