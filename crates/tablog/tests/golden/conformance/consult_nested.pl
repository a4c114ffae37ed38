:- consult('lib/helpers.inc.pl').
both :- helper(1), helper(2).
query(helper(_)).
query(both).
