% differs from ProbLog 2.3: ProbLog 2.3 has no copy_term/2 (UnknownClause); the values follow ISO Prolog
t(1) :- functor(f(a,b), f, 2).
t(2) :- arg(2, f(a,b), b).
t(3) :- f(a,b) =.. [f,a,b].
t(4) :- X =.. [g, 1], X == g(1).
t(5) :- copy_term(f(X, X), f(1, Y)), Y == 1.
t(6) :- length([a,b,c], 3).
t(7) :- length(L, 2), L = [_, _].
t(8) :- atom_length(hello, 5).
t(9) :- atom_codes(ab, [97, 98]).
query(t(_)).
