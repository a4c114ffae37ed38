% Reachability in a 4x4 grid with unreliable edges (right and down).
cell(X, Y) :- between(1, 4, X), between(1, 4, Y).
0.7::right(X, Y) :- cell(X, Y), X < 4.
0.6::down(X, Y) :- cell(X, Y), Y < 4.
go(X, Y, X2, Y) :- right(X, Y), X2 is X + 1.
go(X, Y, X, Y2) :- down(X, Y), Y2 is Y + 1.
reach(X, Y, X, Y).
reach(X, Y, TX, TY) :- go(X, Y, X1, Y1), reach(X1, Y1, TX, TY).
query(reach(1, 1, 4, 4)).
query(reach(1, 1, 2, 3)).
query(reach(2, 2, 4, 1)).
