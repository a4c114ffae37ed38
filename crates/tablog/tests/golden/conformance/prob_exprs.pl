% Probability annotations given as arithmetic expressions.
0.1+0.2::a.
1/4::b.
0.5*0.5::c.
1-0.9::d.
N::e(N) :- member(N, [0.1, 0.25]).
member(X, [X|_]).
member(X, [_|T]) :- member(X, T).
query(a). query(b). query(c). query(d). query(e(_)).
