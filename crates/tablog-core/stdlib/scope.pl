% library(scope): scoped atoms `S:A`. A scope may be a list of scopes (in any order), a
% scoped conjunction holds when each conjunct does, and every goal that holds outside any
% scope (builtins included) holds in every scope.
:- use_module(library(lists)).

S:G :- nonvar(G), G = (A, B), S:A, S:B.
S:G :- nonvar(S), S = [S1|_], S1:G.
S:G :- nonvar(S), \+ is_list(S), [S]:G.
S:G :- nonvar(S), select(X, S, R), [X|R]:G.
_:G :- nonvar(G), try_call(G).
