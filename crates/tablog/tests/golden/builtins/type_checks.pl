t(1) :- var(_).
t(2) :- nonvar(a).
t(3) :- atom(a).
t(4) :- number(1.5).
t(5) :- integer(3).
t(6) :- float(2.0).
t(8) :- compound(f(x)).
t(9) :- callable(foo).
t(10) :- is_list([1,2]).
t(11) :- ground(f(a)).
t(12) :- \+ ground(f(_)).
query(t(_)).
