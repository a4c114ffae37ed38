% findall/3 has one element per proof: a(1) proved through b and through c appears twice.
0.5::b. 0.4::c.
a(1) :- b.
a(1) :- c.
a(2) :- c.
f(L) :- findall(X, a(X), L).
k(L) :- all(X, a(X), L).
n(L) :- all_or_none(X, (a(X), X > 5), L).
query(f(_)). query(k(_)). query(n(_)).
