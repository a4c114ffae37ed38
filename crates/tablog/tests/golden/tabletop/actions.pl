% differs from ProbLog 2.3: ProbLog has no tabletop simulator (library(tabletop) and the tt_* builtins are tablog's own)
% Actions and their discretised effects, read by the effect builtins after each action:
% push moves o1 away into o2 (contact); then tap moves o2 left; grasp relocates o3
% right-and-away. Effects always describe the last action.
:- use_module(library(tabletop)).
:- consult('scene.inc.pl').
run(Step, Effects) :-
    tt_act(push(o1)), tt_step(S1), fx(S1, E1),
    tt_act(tap(o2)), tt_step(S2), fx(S2, E2),
    tt_act(grasp(o3)), tt_step(Step), fx(Step, E3),
    Effects = [E1, E2, E3].
fx(S, step(S, A, M, D, C)) :-
    tt_last_action(A),
    findall(O-K, tt_disp_mag(O, K), M),
    findall(O-K, tt_disp_ori(O, K), D),
    findall(X-Y, (tt_touched(X, Y), X @< Y), C).
query(run(_, _)).
% insert(O, Shape) puts a new object at the default spot (0, -12) cm; a second insert there
% fails (the spot is taken) and does not act.
inserted(P, K, N) :-
    tt_act(insert(o9, cylinder)), tt_shape(o9, cylinder), tt_pos(o9, X, Y), P = X/Y,
    tt_rel_dist(o9, o1, K),
    \+ tt_act(insert(o8, cube)), tt_step(N).
query(inserted(_, _, _)).
