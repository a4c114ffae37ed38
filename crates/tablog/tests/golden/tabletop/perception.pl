% differs from ProbLog 2.3: ProbLog has no tabletop simulator (library(tabletop) and the tt_* builtins are tablog's own)
% Perception builtins read the scene: objects, shapes, positions, relative distance and
% orientation clusters (1-based, split at 6/10/14 cm; sectors centred on the axes), contact.
:- use_module(library(tabletop)).
:- consult('scene.inc.pl').
scene_object(o4, cube, 5, 0).   % touching o1's right side
query(tt_object(_)).
query(tt_shape(_, _)).
query(tt_pos(o2, _, _)).
query(tt_rel_dist(o1, _, _)).
query(tt_rel_ori(o1, _, _)).
query(tt_rel_ori(o2, o1, _)).
query(tt_contact(_, _)).
cubes(L) :- findall(O, tt_shape(O, cube), L).
query(cubes(_)).
left_of(A, B) :- tt_rel_ori(B, A, 5).
query(left_of(_, o1)).
