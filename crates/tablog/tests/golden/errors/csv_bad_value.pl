:- use_module(library(db)).
:- csv_load('csv_bad_value.csv', person).
query(person(_, _)).
