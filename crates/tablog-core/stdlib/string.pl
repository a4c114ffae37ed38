% library(string): atoms as text. concat/2 and join/3 print non-atomic elements.
:- use_module(library(lists)).

concat(L, S) :- '$concat'(L, S).
join(Sep, L, S) :- '$join'(Sep, L, S).
str2lst(S, L) :- '$str2lst'(S, L).
lst2str(L, S) :- '$concat'(L, S).
str2int(S, I) :- '$str2int'(S, I).
sub_string(S, Before, N, After, Sub) :-
    str2lst(S, L),
    sub_list(L, BL, N, AL, SL),
    join('', BL, Before),
    join('', AL, After),
    join('', SL, Sub).
