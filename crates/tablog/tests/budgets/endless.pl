% Grounding that never ends in practice: a billion failing candidates, no ground atom made.
q :- between(1, 1000000000, X), X < 0.
query(q).
