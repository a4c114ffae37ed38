:- use_module(library(nonexistent)).
query(a).
