% The distribution of the sum of three dice, and a conditional.
1/6::d(I, 1); 1/6::d(I, 2); 1/6::d(I, 3); 1/6::d(I, 4); 1/6::d(I, 5); 1/6::d(I, 6) :- between(1, 3, I).
sum3(S) :- d(1, A), d(2, B), d(3, C), S is A + B + C.
all_different :- d(1, A), d(2, B), d(3, C), A \= B, B \= C, A \= C.
query(sum3(S)) :- between(10, 12, S).
query(all_different).
evidence(d(1, 6)).
