r(a, X) :- X is 4/2.
r(b, X) :- X is 2**3.
r(c, X) :- X is 7 mod -2.
r(d, X) :- X is -7 // 2.
r(e, X) :- X is round(2.5).
r(f, X) :- X is max(1, 2.0).
r(g, X) :- X is truncate(-2.5).
r(h, X) :- X is 10 / 4.
r(i, X) :- X is 1.0e20.
r(j, X) :- X is 2/3.
r(k, X) :- X is abs(-3) + sign(-2) * 2.
r(l, X) :- X is 5 /\ 3 + (5 \/ 3) + (1 << 4) + (32 >> 2).
query(r(_,_)).
