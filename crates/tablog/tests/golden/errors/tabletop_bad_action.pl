% An action that is not tap/push/grasp/insert is a type error.
:- use_module(library(tabletop)).
scene_object(o1, cube, 0, 0).
q :- tt_act(throw(o1)).
query(q).
