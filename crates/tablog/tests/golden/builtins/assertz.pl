:- use_module(library(assert)).
:- assertz(base_fact(1)).
:- assertz(base_fact(2)).
assert_t001(X) :- base_fact(X).
query(assert_t001(X)).
assertz_setup :- assertz(dyn_fact(a)), assertz(dyn_fact(b)), fail.
assertz_setup.
assert_t002(X) :- assertz_setup, dyn_fact(X).
query(assert_t002(X)).
0.5::pp.
r :- pp, assertz(qq).
s :- r, qq.
query(s).
0.4::w.
setup2 :- assertz((v :- w)), fail.
setup2.
t :- setup2, v.
query(t).
