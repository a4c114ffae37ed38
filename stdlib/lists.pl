% library(lists): list predicates in the style of SWI-Prolog and ProbLog.
member(X, [X|_]).
member(X, [_|T]) :- member(X, T).

memberchk(X, L) :- once(member(X, L)).

append([], L, L).
append([H|T], L, [H|R]) :- append(T, L, R).

append([], []).
append([L|Ls], As) :- append(L, Ws, As), append(Ls, Ws).

select(X, [X|T], T).
select(X, [H|T], [H|R]) :- select(X, T, R).

nth0(I, L, E) :- nth_(L, 0, I, E).
nth1(I, L, E) :- nth_(L, 1, I, E).
nth_([H|_], B, B, H).
nth_([_|T], B, I, E) :- B1 is B + 1, nth_(T, B1, I, E).

last([X], X).
last([_|T], X) :- last(T, X).

reverse(L, R) :- reverse_(L, [], R).
reverse_([], A, A).
reverse_([H|T], A, R) :- reverse_(T, [H|A], R).

permutation([], []).
permutation(L, [H|T]) :- select(H, L, R), permutation(R, T).

sum_list(L, S) :- sum_list_(L, 0, S).
sum_list_([], S, S).
sum_list_([H|T], A, S) :- A1 is A + H, sum_list_(T, A1, S).
sumlist(L, S) :- sum_list(L, S).

max_list([H|T], M) :- max_list_(T, H, M).
max_list_([], M, M).
max_list_([H|T], A, M) :- A1 is max(A, H), max_list_(T, A1, M).

min_list([H|T], M) :- min_list_(T, H, M).
min_list_([], M, M).
min_list_([H|T], A, M) :- A1 is min(A, H), min_list_(T, A1, M).

numlist(L, H, []) :- L > H.
numlist(L, H, [L|T]) :- L =< H, L1 is L + 1, numlist(L1, H, T).

exclude(_, [], []).
exclude(P, [H|T], R) :- ( call(P, H) -> R = R1 ; R = [H|R1] ), exclude(P, T, R1).

include(_, [], []).
include(P, [H|T], R) :- ( call(P, H) -> R = [H|R1] ; R = R1 ), include(P, T, R1).

delete([], _, []).
delete([H|T], X, R) :- ( H \= X -> R = [H|R1] ; R = R1 ), delete(T, X, R1).

subtract([], _, []).
subtract([H|T], L, R) :- ( memberchk(H, L) -> R = R1 ; R = [H|R1] ), subtract(T, L, R1).

intersection([], _, []).
intersection([H|T], L, R) :- ( memberchk(H, L) -> R = [H|R1] ; R = R1 ), intersection(T, L, R1).

union([], L, L).
union([H|T], L, R) :- ( memberchk(H, L) -> R = R1 ; R = [H|R1] ), union(T, L, R1).

subset([], _).
subset([H|T], L) :- memberchk(H, L), subset(T, L).

list_to_set(L, S) :- list_to_set_(L, [], S).
list_to_set_([], _, []).
list_to_set_([H|T], Seen, R) :- ( memberchk(H, Seen) -> R = R1 ; R = [H|R1] ), list_to_set_(T, [H|Seen], R1).

flatten(L, F) :- once(flatten_(L, [], F0)), F = F0.
flatten_(V, T, [V|T]) :- var(V).
flatten_([], T, T).
flatten_([H|Rest], T, F) :- flatten_(H, F1, F), flatten_(Rest, T, F1).
flatten_(A, T, [A|T]) :- atomic(A), A \= [].

maplist(_, []).
maplist(P, [A|As]) :- call(P, A), maplist(P, As).
maplist(_, [], []).
maplist(P, [A|As], [B|Bs]) :- call(P, A, B), maplist(P, As, Bs).
maplist(_, [], [], []).
maplist(P, [A|As], [B|Bs], [C|Cs]) :- call(P, A, B, C), maplist(P, As, Bs, Cs).

foldl(G, L, A0, A) :- foldl_(L, G, A0, A).
foldl_([], _, A, A).
foldl_([X|Xs], G, A0, A) :- call(G, X, A0, A1), foldl_(Xs, G, A1, A).
