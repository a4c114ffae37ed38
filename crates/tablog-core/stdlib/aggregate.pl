% library(aggregate): head aggregates. `p(G, sum<X>) :- Body.` is lowered to
% `p(G, R) :- '$aggregate'(sum, X, [G], Body, R).`: the solutions of Body (probabilistic ones
% give one answer per set of solutions that can hold together, as all/3 does) are grouped by
% the other head arguments, and each group's values are folded by the aggregate predicate.
:- use_module(library(lists)).
:- use_module(library(apply)).

'$aggregate'(F, X, Group, Body, Result) :-
    all([Group, Body, X], Body, L),
    '$agg_columns'(L, Gs, Vs),
    enum_groups(Gs, Vs, Group, Values),
    call(F, Values, Result).

% aggregate(+Func, ?Var, ?Group, +Body, -(Group, Result)), for custom collectors.
aggregate(F, X, Group, Body, (Group, Result)) :- '$aggregate'(F, X, Group, Body, Result).

'$agg_columns'([], [], []).
'$agg_columns'([[G, _, V]|T], [G|Gs], [V|Vs]) :- '$agg_columns'(T, Gs, Vs).

avg(L, A) :- sum(L, S), length(L, N), A is S / N.
sum(L, S) :- sum_list(L, S).
count(L, N) :- length(L, N).
min([X|T], M) :- '$agg_min'(T, X, M).
max([X|T], M) :- '$agg_max'(T, X, M).
'$agg_min'([], M, M).
'$agg_min'([X|T], A, M) :- X < A, '$agg_min'(T, X, M).
'$agg_min'([X|T], A, M) :- X >= A, '$agg_min'(T, A, M).
'$agg_max'([], M, M).
'$agg_max'([X|T], A, M) :- X >= A, '$agg_max'(T, X, M).
'$agg_max'([X|T], A, M) :- X < A, '$agg_max'(T, A, M).
