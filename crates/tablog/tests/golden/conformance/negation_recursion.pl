% Recursion through negation over distinct ground atoms (locally stratified).
even(0).
even(N) :- N > 0, M is N - 1, \+ even(M).
0.5::flip(N) :- between(1, 5, N).
parity(0, even).
parity(N, P) :- N > 0, M is N - 1, parity(M, Q), ( flip(N), swap(Q, P) ; \+ flip(N), P = Q ).
swap(even, odd).
swap(odd, even).
query(even(4)).
query(even(7)).
query(parity(5, _)).
