% A tabletop builtin without scene_object/4 facts is an error that says what to add.
:- use_module(library(tabletop)).
q :- tt_object(_).
query(q).
