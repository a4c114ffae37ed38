% library(apply): higher-order list predicates with ProbLog 2.3's semantics; the tests of
% include/exclude/partition may be probabilistic (each outcome is its own answer).

include(_, [], []).
include(P, [X|T], [X|S]) :- call(P, X), include(P, T, S).
include(P, [X|T], S) :- \+ call(P, X), include(P, T, S).

exclude(_, [], []).
exclude(P, [X|T], [X|S]) :- \+ call(P, X), exclude(P, T, S).
exclude(P, [X|T], S) :- call(P, X), exclude(P, T, S).

partition(_, [], [], []).
partition(P, [X|T], [X|I], E) :- call(P, X), partition(P, T, I, E).
partition(P, [X|T], I, [X|E]) :- \+ call(P, X), partition(P, T, I, E).

partition(_, [], [], [], []).
partition(P, [X|T], [X|L], E, G) :- call(P, X, <), partition(P, T, L, E, G).
partition(P, [X|T], L, [X|E], G) :- call(P, X, =), partition(P, T, L, E, G).
partition(P, [X|T], L, E, [X|G]) :- call(P, X, >), partition(P, T, L, E, G).

maplist(_, []).
maplist(P, [A|As]) :- call(P, A), maplist(P, As).
maplist(_, [], []).
maplist(P, [A|As], [B|Bs]) :- call(P, A, B), maplist(P, As, Bs).
maplist(_, [], [], []).
maplist(P, [A|As], [B|Bs], [C|Cs]) :- call(P, A, B, C), maplist(P, As, Bs, Cs).
maplist(_, [], [], [], []).
maplist(P, [A|As], [B|Bs], [C|Cs], [D|Ds]) :- call(P, A, B, C, D), maplist(P, As, Bs, Cs, Ds).

convlist(_, [], []).
convlist(P, [A|As], [B|Bs]) :- call(P, A, B), convlist(P, As, Bs).
convlist(P, [A|As], Bs) :- \+ call(P, A, _), convlist(P, As, Bs).

foldl(_, [], A, A).
foldl(P, [X|Xs], A0, A) :- call(P, X, A0, A1), foldl(P, Xs, A1, A).
foldl(_, [], [], A, A).
foldl(P, [X|Xs], [Y|Ys], A0, A) :- call(P, X, Y, A0, A1), foldl(P, Xs, Ys, A1, A).
foldl(_, [], [], [], A, A).
foldl(P, [X|Xs], [Y|Ys], [Z|Zs], A0, A) :- call(P, X, Y, Z, A0, A1), foldl(P, Xs, Ys, Zs, A1, A).
foldl(_, [], [], [], [], A, A).
foldl(P, [X|Xs], [Y|Ys], [Z|Zs], [W|Ws], A0, A) :- call(P, X, Y, Z, W, A0, A1), foldl(P, Xs, Ys, Zs, Ws, A1, A).

foldl_noinit(_, [], []).
foldl_noinit(P, [X|Xs], A) :- foldl(P, Xs, X, A).

scanl(_, [], _, []).
scanl(P, [X|Xs], A0, [A|As]) :- call(P, X, A0, A), scanl(P, Xs, A, As).
scanl(_, [], [], _, []).
scanl(P, [X|Xs], [Y|Ys], A0, [A|As]) :- call(P, X, Y, A0, A), scanl(P, Xs, Ys, A, As).
