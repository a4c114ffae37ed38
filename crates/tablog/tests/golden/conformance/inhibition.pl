% Negative heads as inhibitors of probabilistic causes.
0.6::fire.
0.3::sprinklers_on.
0.9::smoke :- fire.
0.1::smoke.
0.8::\+smoke :- sprinklers_on.
0.7::alarm :- smoke.
query(smoke).
query(alarm).
evidence(alarm).
query(fire).
