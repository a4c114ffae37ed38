% ProbLog 2.3's is_list/1 accepts a partial list whose tail is unbound (a ProbLog quirk, followed so the answers agree; see docs/conformance.md).
a :- is_list([a,b|_]).
b :- is_list(_).
c :- is_list([a|b]).
d :- is_list([]).
e :- is_list([a,b]).
query(a). query(b). query(c). query(d). query(e).
