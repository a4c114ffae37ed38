% Several pieces of evidence, some negative, on a shared cause.
0.1::virus.
0.05::bug.
0.9::crash :- virus.
0.6::crash :- bug.
0.7::slow :- virus.
0.2::slow :- \+ virus, \+ bug.
0.8::popup :- virus.
evidence(crash).
evidence(slow, true).
evidence(popup, false).
query(virus).
query(bug).
