% task: dt
% A decision annotated disjunction: exactly one of a, b, c is chosen.
0.3::rain.
?::a; ?::b; ?::c.
win :- a, rain.
win :- b, \+rain.
utility(win, 10).
utility(c, 4).
