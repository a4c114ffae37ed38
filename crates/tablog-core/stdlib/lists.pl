% library(lists): list predicates with ProbLog 2.3's semantics. Everything is written without
% cut or if-then-else (`\+` instead), so it stays correct when the elements or the tests
% depend on probabilistic facts.

member(X, [X|_]).
member(X, [_|T]) :- member(X, T).

memberchk(X, L) :- '$once'(member(X, L)).

append([], L, L).
append([H|T], L, [H|R]) :- append(T, L, R).

append(Ls, L) :- '$append_all'(Ls, L).
'$append_all'([], []).
'$append_all'([L|Ls], As) :- append(L, Ws, As), '$append_all'(Ls, Ws).

prefix(P, L) :- append(P, _, L).

select(X, [X|T], T).
select(X, [H|T], [H|R]) :- select(X, T, R).

selectchk(X, L, R) :- '$once'(select(X, L, R)).

select(X, [X|T], Y, [Y|T]).
select(X, [H|T], Y, [H|R]) :- select(X, T, Y, R).

selectchk(X, L, Y, R) :- '$once'(select(X, L, Y, R)).

nextto(X, Y, [X, Y|_]).
nextto(X, Y, [_|T]) :- nextto(X, Y, T).

delete([], _, []).
delete([H|T], X, [H|R]) :- X \= H, delete(T, X, R).
delete([H|T], X, R) :- \+ X \= H, delete(T, X, R).

nth0(I, L, E) :- nth0(I, L, E, _).
nth1(I, L, E) :- nth1(I, L, E, _).
nth0(I, L, E, R) :- integer(I), I >= 0, '$nth_at'(I, L, E, R).
nth0(I, L, E, R) :- var(I), '$nth_enum'(L, 0, I, E, R).
nth1(I, L, E, R) :- integer(I), I >= 1, I0 is I - 1, '$nth_at'(I0, L, E, R).
nth1(I, L, E, R) :- var(I), '$nth_enum'(L, 1, I, E, R).
'$nth_at'(0, [E|R], E, R).
'$nth_at'(I, [H|T], E, [H|R]) :- I > 0, I1 is I - 1, '$nth_at'(I1, T, E, R).
'$nth_enum'([E|R], B, B, E, R).
'$nth_enum'([H|T], B, I, E, [H|R]) :- B1 is B + 1, '$nth_enum'(T, B1, I, E, R).

last([X], X).
last([_|T], X) :- last(T, X).

head([H|_], H).

proper_length(L, N) :- is_list(L), length(L, N).
same_length(A, B) :- length(A, N), length(B, N).

reverse(L, R) :- '$reverse'(L, [], R).
'$reverse'([], A, A).
'$reverse'([H|T], A, R) :- '$reverse'(T, [H|A], R).

permutation([], []).
permutation(L, [H|T]) :- L = [_|_], select(H, L, R), permutation(R, T).

flatten(L, F) :- '$flatten'(L, F, []).
'$flatten'(V, [V|T], T) :- var(V).
'$flatten'([], T, T).
'$flatten'([H|Rest], F, T) :- '$flatten'(H, F, F1), '$flatten'(Rest, F1, T).
'$flatten'(A, [A|T], T) :- nonvar(A), \+ is_list(A), A \= [_|_].

sum_list(L, S) :- '$sum_list'(L, 0, S).
'$sum_list'([], S, S).
'$sum_list'([X|T], A, S) :- B is A + X, '$sum_list'(T, B, S).
sumlist(L, S) :- sum_list(L, S).

max_list([X|T], M) :- '$max_list'(T, X, M).
'$max_list'([], M, M).
'$max_list'([X|T], A, M) :- A > X, '$max_list'(T, A, M).
'$max_list'([X|T], A, M) :- A =< X, '$max_list'(T, X, M).

min_list([X|T], M) :- '$min_list'(T, X, M).
'$min_list'([], M, M).
'$min_list'([X|T], A, M) :- A < X, '$min_list'(T, A, M).
'$min_list'([X|T], A, M) :- A >= X, '$min_list'(T, X, M).

max_member(M, [X|T]) :- '$max_member'(T, X, M).
'$max_member'([], M, M).
'$max_member'([X|T], A, M) :- A @> X, '$max_member'(T, A, M).
'$max_member'([X|T], A, M) :- A @=< X, '$max_member'(T, X, M).

min_member(M, [X|T]) :- '$min_member'(T, X, M).
'$min_member'([], M, M).
'$min_member'([X|T], A, M) :- A @=< X, '$min_member'(T, A, M).
'$min_member'([X|T], A, M) :- A @> X, '$min_member'(T, X, M).

numlist(L, L, [L]).
numlist(L, H, [L|T]) :- L < H, L1 is L + 1, numlist(L1, H, T).

is_set(L) :- sort(L, S), same_length(L, S).

list_to_set(L, S) :- '$list_to_set'(L, [], S).
'$list_to_set'([], _, []).
'$list_to_set'([H|T], Seen, R) :- memberchk(H, Seen), '$list_to_set'(T, Seen, R).
'$list_to_set'([H|T], Seen, [H|R]) :- \+ memberchk(H, Seen), '$list_to_set'(T, [H|Seen], R).

intersection([], _, []).
intersection([X|T], S, [X|R]) :- memberchk(X, S), intersection(T, S, R).
intersection([X|T], S, R) :- \+ memberchk(X, S), intersection(T, S, R).

union([], S, S).
union([X|T], S, R) :- memberchk(X, S), union(T, S, R).
union([X|T], S, [X|R]) :- \+ memberchk(X, S), union(T, S, R).

subset([], _).
subset([X|T], S) :- memberchk(X, S), subset(T, S).

subtract([], _, []).
subtract([X|T], D, R) :- memberchk(X, D), subtract(T, D, R).
subtract([X|T], D, [X|R]) :- \+ memberchk(X, D), subtract(T, D, R).

unzip([], [], []).
unzip([(X, Y)|T], [X|Xs], [Y|Ys]) :- unzip(T, Xs, Ys).
zip(A, B, AB) :- unzip(AB, A, B).

make_list(0, _, []).
make_list(N, X, [X|T]) :- N > 0, N1 is N - 1, make_list(N1, X, T).

sub_list(L, B, N, A, S) :- append(Bl, Rest, L), append(Sl, Al, Rest), length(Sl, N), B = Bl, A = Al, S = Sl.

% enum_groups(+Groups, +Values, ?Group, -GroupValues): each distinct group (in standard
% order) with the values at its positions; enum_groups(+Pairs, ?Group, -Values) on (G, V) pairs.
enum_groups(Gs, Vs, G, GVs) :- sort(Gs, Keys), member(G, Keys), '$group_values'(Gs, Vs, G, GVs).
enum_groups(Pairs, G, Vs) :- unzip(Pairs, Gs, Values), enum_groups(Gs, Values, G, Vs).
'$group_values'([], [], _, []).
'$group_values'([G1|Gs], [V|Vs], G, [V|R]) :- G1 == G, '$group_values'(Gs, Vs, G, R).
'$group_values'([G1|Gs], [_|Vs], G, R) :- G1 \== G, '$group_values'(Gs, Vs, G, R).

% select_uniform(+ID, +Values, -Value, -Rest): one element, each with probability 1/N;
% calls with the same ID and list make the same choice.
select_uniform(ID, Values, Value, Rest) :-
    length(Values, N), N > 0, W is 1 / N, make_list(N, W, Ws),
    select_weighted(ID, Ws, Values, Value, Rest).

% select_weighted(+ID, +Weights, +Values, -Value, -Rest): element I with probability
% W_I / sum(Weights), as a chain of binary choices (the last one is taken when reached).
select_weighted(ID, Ws, Values, Value, Rest) :-
    sum_list(Ws, Total), Total > 0, '$select_weighted'(ID, Total, Ws, Values, Value, Rest).
select_weighted(ID, Pairs, Value, Rest) :-
    unzip(Pairs, Ws, Values), select_weighted(ID, Ws, Values, Value, Rest).

P::'$sw_choice'(_ID, P, _Ws, _X, _Xs).
'$select_weighted'(_, _, [_|_], [X], X, []).
'$select_weighted'(ID, Total, [W|Ws], [X|Xs], X, Xs) :-
    Xs \= [], P is W / Total, '$sw_choice'(ID, P, Ws, X, Xs).
'$select_weighted'(ID, Total, [W|Ws], [X|Xs], Y, [X|Rest]) :-
    Xs \= [], P is W / Total, \+ '$sw_choice'(ID, P, Ws, X, Xs),
    Total1 is Total - W, '$select_weighted'(ID, Total1, Ws, Xs, Y, Rest).
