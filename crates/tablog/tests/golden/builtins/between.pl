0.5::p(X) :- between(1, 3, X).
all :- p(1), p(2), p(3).
query(all). query(p(2)).
