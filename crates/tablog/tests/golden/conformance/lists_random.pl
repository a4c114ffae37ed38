% Random lists: each position is a random colour; count colours.
:- use_module(library(lists)).
0.5::colour(I, red); 0.3::colour(I, green); 0.2::colour(I, blue).
rlist(0, []).
rlist(N, [C|T]) :- N > 0, colour(N, C), M is N - 1, rlist(M, T).
count_red([], 0).
count_red([red|T], N) :- count_red(T, M), N is M + 1.
count_red([C|T], N) :- C \= red, count_red(T, N).
reds(K) :- rlist(3, L), count_red(L, K).
has_blue :- rlist(3, L), member(blue, L).
query(reds(_)).
query(has_blue).
query(rlist(2, _)).
