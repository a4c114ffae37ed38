% differs from ProbLog 2.3: ProbLog has no tabletop simulator (library(tabletop) and the tt_* builtins are tablog's own)
% Cluster boundaries seen from a program: relative distance splits at exactly 6, 10 and 14 cm
% (6 cm is cluster 2, 5.99 cm cluster 1), whatever the f32 rounding of the poses.
:- use_module(library(tabletop)).
scene_object(a, cube, 0, 0).
scene_object(b, cube, 0, 6).
scene_object(c, cylinder, -10, 0).
scene_object(d, cube, 14, 0).
scene_object(e, cylinder, 0, -5.99).
scene_object(f, cube, 0, -19.99).
query(tt_rel_dist(a, _, _)).
query(tt_rel_dist(e, f, _)).
query(tt_rel_ori(a, _, _)).
