v(1, X) :- X is min(3, 2.5).
v(2, X) :- X is 7 mod -2.
v(3, X) :- X is -7 // 2.
v(4, X) :- X is 5 rem 3.
v(5, X) :- X is sign(-3.5).
v(6, X) :- X is floor(-2.5).
v(7, X) :- X is ceiling(2.1).
v(8, X) :- X is 3 << 2.
v(9, X) :- X is 12 >> 1.
v(10, X) :- X is 6 /\ 3.
v(11, X) :- X is 6 \/ 3.
v(12, X) :- X is log(100) / log(10).
v(13, X) :- X is atan2(1, 1).
v(14, X) :- X is e ** 2.
v(15, X) :- X is float_integer_part(3.7).
v(16, X) :- X is float_fractional_part(3.75).
v(17, X) :- X is integer(2.5).
v(19, X) :- X is 2 ** 0.5.
v(20, X) :- X is cos(pi).
query(v(_, _)).
