n(1). n(2). n(3).
0.5::odd(X) :- n(X), X mod 2 =:= 1.
query(odd(X)).
