% Monty Hall: switching wins with probability 2/3.
1/3::prize(1); 1/3::prize(2); 1/3::prize(3).
select_door(1).

member(X, [X|_]).
member(X, [_|T]) :- member(X, T).

open_door(A) :- prize(P), select_door(S), member(A, [1, 2, 3]), A \= P, A \= S,
    \+ (member(B, [1, 2, 3]), B < A, B \= P, B \= S).
win_keep :- select_door(A), prize(A).
win_switch :- member(A, [1, 2, 3]), \+ select_door(A), prize(A), \+ open_door(A).

query(prize(_)).
query(open_door(_)).
query(win_keep).
query(win_switch).
