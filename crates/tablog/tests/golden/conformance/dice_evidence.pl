% A die is thrown until a six; what is the chance the first six arrives at throw N?
1/6::six(N); 5/6::other(N) :- between(1, 5, N).

first_six(1) :- six(1).
first_six(N) :- N > 1, M is N - 1, no_six_until(M), six(N).
no_six_until(0).
no_six_until(N) :- N > 0, other(N), M is N - 1, no_six_until(M).

query(first_six(1)).
query(first_six(3)).
query(first_six(5)).
evidence(other(1)).
