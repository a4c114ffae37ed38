:- consult('no_such_file.pl').
query(a).
