% task: mpe
% An annotated disjunction under negative evidence: the head chosen by the most probable
% world is not the most probable head.
0.3::c(r); 0.5::c(g); 0.1::c(b).
0.4::d(X) :- c(X).
0.6::e.
f :- d(g), e.
f :- c(b).
evidence(f, false).
query(c(r)).
query(c(g)).
query(c(b)).
query(d(g)).
