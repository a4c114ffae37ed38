% Two fair dice: the sum and the events built from it.
1/6::die(D, 1); 1/6::die(D, 2); 1/6::die(D, 3); 1/6::die(D, 4); 1/6::die(D, 5); 1/6::die(D, 6) :- dice(D).
dice(first). dice(second).

total(S) :- die(first, A), die(second, B), S is A + B.
double :- die(first, X), die(second, X).
odd(D) :- die(D, X), X mod 2 =:= 1.
at_least_ten :- total(S), S >= 10.

query(total(7)).
query(total(2)).
query(double).
query(odd(first)).
query(at_least_ten).
