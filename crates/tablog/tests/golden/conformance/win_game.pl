% A game on a probabilistic move graph: a position is won if some move leads to a lost one.
0.7::move(a, b). 0.6::move(b, c). 0.5::move(a, c). 0.4::move(c, d). 0.9::move(b, d).
win(X) :- move(X, Y), \+ win(Y).
query(win(a)).
query(win(b)).
query(win(c)).
