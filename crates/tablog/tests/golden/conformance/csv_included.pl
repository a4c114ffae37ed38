:- use_module(library(db)).
:- consult('data/sub/scores.inc.pl').
0.5::pass(I) :- score(I, S, _), S > 5.
good(L) :- score(I, _, L), pass(I).
query(score(2, _, _)).
query(score(_, 7.0, _)).
query(score(_, _, high)).
query(good(_)).
