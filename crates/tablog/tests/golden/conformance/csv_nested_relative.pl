% differs from ProbLog 2.3: a csv_load/2 path in a consulted file is relative to that file (ProbLog looks beside the main file only and raises UserError)
:- use_module(library(db)).
:- consult('data/sub/scores_local.inc.pl').
query(score(_, _, low)).
