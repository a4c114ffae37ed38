% differs from ProbLog 2.3: ProbLog does not pass the binding X = k made by the first head argument to the second in the call p(X, X), so nonvar(V) fails there (q: 0); Prolog's unification gives q: 1, and so does tablog
p(k, V) :- nonvar(V).
q :- p(X, X).
0.4::a.
r :- a, p(Y, Y).
query(q).
query(r).
