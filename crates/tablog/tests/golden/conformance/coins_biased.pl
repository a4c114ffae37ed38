% Coins with different biases; at least one head, and heads given a condition.
0.5::heads(c1).
0.6::heads(c2).
0.7::heads(c3).
coin(c1). coin(c2). coin(c3).

someheads :- coin(C), heads(C).
allheads :- heads(c1), heads(c2), heads(c3).
tails(C) :- coin(C), \+ heads(C).
exactly_one :- heads(X), \+ (coin(Y), Y \= X, heads(Y)).

query(someheads).
query(allheads).
query(tails(c2)).
query(exactly_one).
