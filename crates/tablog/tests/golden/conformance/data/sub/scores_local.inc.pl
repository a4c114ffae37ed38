% Loaded by csv_nested_relative.pl; the path is relative to this file.
:- csv_load('scores.csv', score).
