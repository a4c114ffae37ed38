% A call made after assertz/1 sees the new clause even if the same call was answered before.
:- use_module(library(assert)).
0.5::lucky.
member_of(ann).
all_members(L) :- findall(X, member_of(X), L).
join(L) :- lucky, assertz(member_of(bob)), all_members(L).
query(all_members(_)).
query(join(_)).
