% Toss a coin at most four times until the first head.
0.5::toss(T, h); 0.5::toss(T, t) :- between(1, 4, T).
first_head(T) :- between(1, 4, T), toss(T, h), \+ earlier_head(T).
earlier_head(T) :- between(1, 4, S), S < T, toss(S, h).
no_head :- \+ first_head(_).
query(first_head(_)).
query(no_head).
