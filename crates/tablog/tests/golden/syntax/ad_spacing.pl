0.3 :: x(1) ; 0.7 :: x(2) :- true.
query(x(1)).
