w(1, 0.2). w(2, 0.9).
P::f(X) :- w(X, P).
query(f(1)). query(f(2)).
