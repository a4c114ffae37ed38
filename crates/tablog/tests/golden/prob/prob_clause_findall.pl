p(X, Y) :- between(1,3,X), q(Y).
q(a).
q(b).
0.4::all_p(L) :- findall(X, p(X,_), L).
query(all_p(_)).
