% task: explain
% The burglary network: the proofs of alarm are disjoint (they differ in burglary or
% earthquake), so each adds its own probability. The evidence conditions only the last
% values, as problog explain ignores it. Rule choices print as choice(LINE,INDEX,HEAD)
% (ProbLog: choice(N,INDEX,HEAD) with an internal clause number N).
0.1::burglary.
0.2::earthquake.
0.9::alarm :- burglary, earthquake.
0.8::alarm :- burglary, \+earthquake.
0.3::alarm :- \+burglary, earthquake.
0.7::calls :- alarm.
0.05::calls :- \+alarm.
evidence(calls).
query(burglary).
query(alarm).
