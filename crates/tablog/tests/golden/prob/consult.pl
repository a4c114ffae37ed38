:- consult('shared_facts.inc.pl').
c :- a, b.
query(c).
