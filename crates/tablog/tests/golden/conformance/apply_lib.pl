:- use_module(library(apply)).
:- use_module(library(lists)).
0.5::ok(1). 0.6::ok(2). 0.7::ok(3).
double(X, Y) :- Y is 2 * X.
add(X, A, B) :- B is A + X.
all_ok :- maplist(ok, [1, 2, 3]).
doubled(L) :- maplist(double, [1, 2, 3], L).
total(S) :- foldl(add, [1, 2, 3, 4], 0, S).
good(L) :- include(ok, [1, 2, 3], L).
query(all_ok).
query(doubled(_)).
query(total(_)).
query(good(_)).
