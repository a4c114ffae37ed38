p(X) :- length(X, Y). query(p(_)).
