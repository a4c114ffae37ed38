val(a, X) :- X is 7 / 2.
val(b, X) :- X is 7 // 2.
val(c, X) :- X is 2 ** 3.
val(d, X) :- X is 2 ^ 3.
val(e, X) :- X is 2.0 * 3.
val(f, X) :- X is sqrt(16).
val(g, X) :- X is max(3, 4.0).
val(h, X) :- X is -7 mod 3.
val(i, X) :- X is truncate(3.7).
val(j, X) :- X is 10 / 4.
val(k, X) :- X is pi.
val(l, X) :- X is abs(-3).
val(m, X) :- X is 1.0e10.
val(n, X) :- X is 1.0e-5.
val(o, X) :- X is 123456789.0 * 10.
val(p, X) :- X is 1/3.
val(q, X) :- X is exp(1).
val(r, X) :- X is 2 ** (-1).
val(s, X) :- X is 4 / 2.
val(t, X) :- X is round(2.5).
val(u, X) :- X is 1.0e16.
val(v, X) :- X is 0.1 + 0.2.
query(val(_, _)).
