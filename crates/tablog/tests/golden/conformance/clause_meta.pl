0.4::rain.
0.7::umbrella :- rain.
dry :- \+ rain.
rule_of(H, B) :- clause(H, B).
prob_of(H, P) :- clause(H, _, P).
query(rule_of(dry, _)).
query(prob_of(umbrella, _)).
