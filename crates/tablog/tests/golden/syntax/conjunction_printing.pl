t(X) :- X = (a, b, c).
t(X) :- X = ((a;b), c).
t(X) :- X = (a;b;c).
t(X) :- X = f((a;b)).
t(X) :- X = [(a,b)].
t(X) :- X = (a->b;c).
t(X) :- X = (\+ (a, b)).
query(t(_)).
