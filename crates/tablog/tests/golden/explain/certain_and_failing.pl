% task: explain
% A conjunction of facts, a fact, a certain atom and an atom without derivations.
0.3::a.
0.6::b.
c :- a, b.
k.
z :- fail.
query(c).
query(a).
query(k).
query(z).
