p :- findall(X, q(X), L), length(L, 1).
q(1) :- p.
query(p).
