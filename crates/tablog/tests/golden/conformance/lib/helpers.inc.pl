% Loaded by consult_nested.pl; it loads a file relative to itself.
:- consult('inner/more.inc.pl').
0.5::helper(X) :- base(X).
