% The list of coins that land heads.
0.5::heads(c1). 0.4::heads(c2). 0.9::heads(c3).
coin(c1). coin(c2). coin(c3).
up(L) :- findall(C, (coin(C), heads(C)), L).
nheads(N) :- up(L), length(L, N).
query(up(_)).
query(nheads(_)).
