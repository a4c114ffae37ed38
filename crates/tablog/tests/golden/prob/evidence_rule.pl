p(1). p(2).
0.5::f(X) :- p(X).
g(X) :- f(X).
evidence(g(X), true) :- p(X).
query(f(1)).
