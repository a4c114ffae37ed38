0.5::p(X) :- q(X).
q(_).
r(X) :- p(X).
query(r(1)).
0.3::s(_).
query(s(_)).
