% differs from ProbLog 2.3: ProbLog has no tabletop simulator (library(tabletop) and the tt_* builtins are tablog's own)
% tt_imagine runs an action on a copy of the world: the effects come back, the world does
% not change, and the real action then does exactly what was imagined.
:- use_module(library(tabletop)).
:- use_module(library(lists)).
:- consult('scene.inc.pl').
scene_option(action_noise, 1).
scene_option(seed, 7).
check(Imagined, Step, Same) :-
    tt_imagine(push(o1), Imagined),
    tt_step(Step),
    tt_act(push(o1)),
    findall(disp_mag(O, M), tt_disp_mag(O, M), Real),
    findall(disp_mag(O, M), member(disp_mag(O, M), Imagined), ImaginedMags),
    ( Real == ImaginedMags -> Same = yes ; Same = no ).
query(check(_, _, _)).
% A blocked grasp fails without acting: o4 stands in the hand's way.
scene_object(o4, cylinder, 20, 0).
scene_object(o5, cube, 20, 5.5).
blocked(N) :- \+ tt_imagine(grasp(o5), _), \+ tt_act(grasp(o5)), tt_step(N).
query(blocked(_)).
