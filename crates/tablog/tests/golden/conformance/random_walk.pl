% A random walk on a line: each step goes left or right.
0.5::step(T, left); 0.5::step(T, right) :- between(1, 4, T).
pos(0, 0).
pos(T, X) :- T > 0, T1 is T - 1, pos(T1, X1), step(T, D), move(D, X1, X).
move(left, X, Y) :- Y is X - 1.
move(right, X, Y) :- Y is X + 1.
query(pos(4, _)).
back_home :- pos(4, 0).
query(back_home).
