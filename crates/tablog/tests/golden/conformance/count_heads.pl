% The number of heads among five biased coins, via findall and length.
:- use_module(library(lists)).
coin(1, 0.5). coin(2, 0.6). coin(3, 0.3). coin(4, 0.8). coin(5, 0.5).
P::heads(C) :- coin(C, P).
num_heads(N) :- findall(C, (coin(C, _), heads(C)), L), length(L, N).
majority :- num_heads(N), N >= 3.
query(num_heads(_)).
query(majority).
