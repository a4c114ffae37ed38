% Integer edges that fit in 64 bits: the smallest integer as a literal, Python's `%` with a
% divisor of -1 and of either sign, and right shifts past the width.
v(min, X) :- X = -9223372036854775808.
v(min_mod, X) :- M is -9223372036854775807 - 1, X is M mod -1.
v(min_rem, X) :- M is -9223372036854775807 - 1, X is M rem -1.
v(mod_signs, [A, B, C, D]) :- A is 7 mod 3, B is -7 mod 3, C is 7 mod -3, D is -7 mod -3.
v(shift_far, [A, B]) :- A is 5 >> 70, B is -5 >> 70.
v(shift_top, X) :- X is 1 << 62.
v(neg_shift_top, X) :- X is -1 << 63.
v(floor_div, [A, B]) :- A is -7 // 2, B is 7 // -2.
query(v(_, _)).
