t(1) :- atom(foo), \+ atom(1), \+ atom(X), var(X).
t(2) :- number(1.5), integer(3), \+ integer(3.0), float(3.0).
t(3) :- compound(f(x)), \+ compound(foo), callable(foo), callable(f(x)).
t(4) :- is_list([1, 2]), ground(f(a)), \+ ground(f(_)).
t(5) :- atomic(a), atomic(1), \+ atomic(f(a)), nonvar(a).
t(6) :- X = f(Y), Y = 1, X == f(1), \+ X == f(2).
t(7) :- compare(O, 1, 2), O = (<), 1 @< a, a @< f(a), f(a) @< f(a, b).
t(8) :- functor(f(a, b), N, A), N == f, A == 2, arg(2, f(a, b), B), B == b, T =.. [g, 1], T == g(1).
t(9) :- length([a, b, c], N), N == 3, sort([c, a, b, a], S), S == [a, b, c].
t(10) :- between(1, 3, X), X > 2, succ(4, S), S == 5, plus(2, P, 5), P == 3.
query(t(_)).
