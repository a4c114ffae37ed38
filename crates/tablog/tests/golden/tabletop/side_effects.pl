% differs from ProbLog 2.3: ProbLog has no tabletop simulator (library(tabletop) and the tt_* builtins are tablog's own)
% When actions happen during grounding (the rule in src/tabletop.rs): once per call site and
% action, in program order, never replayed by tabling.
:- use_module(library(tabletop)).
:- use_module(library(lists)).
:- consult('scene.inc.pl').

% A recursive predicate that acts: the SCC of reach(_) is re-run to a fixpoint, but its push
% happens once (N = 1), and the re-runs see the world right after it (tt_pos in a replay).
reach(X) :- tt_act(push(o1)), tt_pos(o1, _, Y), Y > 5, X = o1.
reach(Y) :- reach(X), link(X, Y).
link(o1, o2).
link(o2, o3).
link(o3, o1).
count(L, N) :- findall(X, reach(X), L0), sort(L0, L), tt_step(N).
query(count(_, _)).
% Another variant, reach(o3), is another call: it pushes again (step 2).
again(N) :- reach(o3), tt_step(N).
query(again(_)).

% Two call sites with the same action: two pushes, in program order; the second starts where
% the first left o1, and perception after it sees both.
twice(Y1, Y2) :- tt_act(push(o3)), tt_pos(o3, _, Y1), tt_act(push(o3)), tt_pos(o3, _, Y2).
query(twice(_, _)).

% A tabled call is evaluated once: calling it again does not act again.
tap_o2 :- tt_act(tap(o2)).
both(N) :- tap_o2, tap_o2, tt_step(N).
query(both(_)).

% Backtracking into one call site with another action is another call.
each(L) :- findall(A-S, (member(A, [tap(o1), push(o1)]), tt_act(A), tt_step(S)), L).
query(each(_)).
