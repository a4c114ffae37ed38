% Conditioning on a sum: which first die values remain possible?
1/6::die(D, 1); 1/6::die(D, 2); 1/6::die(D, 3); 1/6::die(D, 4); 1/6::die(D, 5); 1/6::die(D, 6) :- member(D, [a, b]).
member(X, [X|_]).
member(X, [_|T]) :- member(X, T).
sum(S) :- die(a, X), die(b, Y), S is X + Y.
evidence(sum(9)).
query(die(a, _)).
