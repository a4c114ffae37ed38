% Probabilities computed from data.
count(a, 3). count(b, 1). total(4).
P::pick(X) :- count(X, C), total(T), P is C / T.
query(pick(a)).
query(pick(b)).
