% differs from ProbLog 2.3: problog map scores the sum of per-query marginals; tablog the joint assignment's conditional probability
% task: map
% The most probable explanation of a wet lawn among rain, sprinkler and a burst pipe.
0.3::rain.
0.4::sprinkler.
0.05::burst.
0.9::wet :- rain.
0.8::wet :- sprinkler.
0.99::wet :- burst.
0.7::cloudy :- rain.
0.1::cloudy :- \+rain.
evidence(wet).
evidence(cloudy, false).
query(rain).
query(sprinkler).
query(burst).
