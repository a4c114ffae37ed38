% findall/3's result must be a variable or a list: ProbLog's CallModeError.
0.5::a(1). 0.5::a(2).
p(L) :- findall(X, a(X), foo), L = 1.
query(p(_)).
