% Positive cycles with stratified negation on top.
0.5::link(a, b). 0.5::link(b, a). 0.4::link(b, c). 0.7::link(c, d). 0.2::link(d, b).
reach(X, Y) :- link(X, Y).
reach(X, Y) :- link(X, Z), reach(Z, Y).
isolated(X) :- node(X), \+ reach(a, X).
node(a). node(b). node(c). node(d).
loop(X) :- reach(X, X).
query(isolated(X)) :- node(X).
query(loop(X)) :- node(X).
