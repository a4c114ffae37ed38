% A probabilistic road network read from a CSV table (library(db)).
:- use_module(library(db)).
:- csv_load('data/roads.csv', road).
P::open(X, Y) :- road(X, Y, P).
route(X, Y) :- open(X, Y).
route(X, Y) :- open(X, Z), route(Z, Y).
query(route(amsterdam, arnhem)).
query(route(amsterdam, 'den haag')).
query(route(haarlem, Y)).
query(road(amsterdam, _, _)).
