:- use_module(library(db)).
:- csv_load('no_such_table.csv', person).
query(person(_, _)).
