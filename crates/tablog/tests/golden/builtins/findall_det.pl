n(3). n(1). n(2).
r(L) :- findall(X, n(X), L).
s(S) :- findall(X, n(X), L), sort(L, S).
query(r(_)). query(s(_)).
