% library(cut): indexed soft cut. For clauses `r(I, Args...)` with an index first argument,
% `cut(r(Args...))` succeeds with the clause of the lowest index whose body succeeds (in
% every possible world, only that one); `cut(r(Args...), I)` also returns the index.

cut(Call) :- cut(Call, _).
cut(Call, Index) :-
    Call =.. [P|Args],
    Indexed =.. [P, Index|Args],
    all(Index, clause(Indexed, _), Found),
    sort(Found, Ordered),
    '$cut_first'(Ordered, Index, Indexed).

'$cut_first'([I|_], I, Indexed) :- call(Indexed).
'$cut_first'([I|Is], Index, Indexed) :- \+ (Index = I, call(Indexed)), '$cut_first'(Is, Index, Indexed).
