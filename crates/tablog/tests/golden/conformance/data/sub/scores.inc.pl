% Loaded by csv_included.pl; the path is relative to the main file, where ProbLog 2.3 looks.
:- csv_load('data/sub/scores.csv', score).
