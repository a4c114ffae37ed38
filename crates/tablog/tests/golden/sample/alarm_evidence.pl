% differs from ProbLog 2.3: sampled estimates from tablog's seeded stream (problog sample draws another stream); tests/sample.rs asserts they lie within 0.015 of the exact probabilities
% task: sample 20000 1
% The burglary network with evidence, by rejection sampling.
person(john).
person(mary).
0.3::burglary.
0.2::earthquake.
0.9::alarm :- burglary, earthquake.
0.8::alarm :- burglary, \+earthquake.
0.1::alarm :- \+burglary, earthquake.
0.8::calls(X) :- alarm, person(X).
0.1::calls(X) :- \+alarm, person(X).
evidence(calls(john), true).
query(burglary).
query(earthquake).
query(alarm).
query(calls(mary)).
