% task: mpe
% Without evidence: the most probable world of all, projected on the queries (a certain
% query is not printed).
0.3::a.
0.6::b.
c :- a, b.
k.
query(c).
query(a).
query(k).
