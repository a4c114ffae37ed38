:- use_module(library(db)).
:- csv_load('data/people.csv', person).
old(X) :- person(X, A), A > 35.
query(person(_, _)).
query(old(_)).
