0.3::e(a, b). 0.4::e(b, c). 0.5::e(a, c).
p(X, Y) :- e(X, Y).
p(X, Y) :- e(X, Z), p(Z, Y).
query(p(a, _)).
query(p(_, c)).
