% library(collect): `Body => Group/Collector(Args...)` calls `collect_Collector(Body, Group,
% Args...)`; `Body => Collector(Args...)` uses the group `none`. collect_list/3,4 is bundled;
% programs define further collectors (often through aggregate/5).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(aggregate)).

'=>'(Body, Group/Collector) :- '$collect'(Body, Group, Collector).
'=>'(Body, Collector) :- Collector \= _/_, '$collect'(Body, none, Collector).

'$collect'(Body, Group, Collector) :-
    Collector =.. [Name|Args],
    atom_concat(collect_, Name, Pred),
    Call =.. [Pred, Body, Group|Args],
    call(Call).

collect_list(Body, Y, Result) :- collect_list(Body, none, Y, Result).
collect_list(Body, Group, Y, Result) :- collectgroup(Body, Y, Group, Result).

collectgroup(Body, Var, Group, Values) :-
    all_or_none((Group, Var), Body, Pairs),
    enum_groups(Pairs, Group, Values).
