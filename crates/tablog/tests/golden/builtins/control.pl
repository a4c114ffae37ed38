% differs from ProbLog 2.3: ProbLog 2.3 has no ignore/1 and no if-then-else (UnknownClause); the values follow ISO Prolog
t(1) :- once(member_(X, [a,b])), X == a.
t(2) :- forall(member_(X, [1,2]), X > 0).
t(3) :- ignore(fail).
t(4) :- \+ forall(member_(X, [1,-2]), X > 0).
t(5) :- (fail ; true).
t(6) :- (true -> fail ; true) ; true.
member_(X, [X|_]).
member_(X, [_|T]) :- member_(X, T).
query(t(_)).
