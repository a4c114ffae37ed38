% Found by the SLD oracle (crates/tablog-core/tests/sld_oracle.rs, seed 463): s needs p2(_), whose answer p2(k) from the general call p0(_,_) needs c(k) or the rule for p0(k,k); only the ground call p2(k) has the certain derivation through p0(k,a) (nonvar/1).
0.7::x.
0.9::y.
0.5::f(a).
0.1::f(b).
0.6::f(k).
d(a).
d(b).
d(k).
0.2::c(a).
e(V0, V1) :- fail.
dom(a).
dom(b).
dom(k).
0.5::p0(k, k) :- d(k).
p0(V0, b) :- c(V0).
p0(V0, a) :- nonvar(V0), V0 \= k.
p1(b, V0) :- V0 = V0, y.
p1(k, V0) :- p0(V0, V1), V1 = k.
p1(V0, b) :- var(V0), V0 = V0, V0 = b.
p2(V0) :- p0(V0, V1), d(V1).
p2(V0) :- p0(k, V1).
q2(V0) :- p2(V0), dom(V0).
q1(V0, V1) :- p1(V0, V1), dom(V0), dom(V1).
s :- p2(V0).
query(q2(a)).
query(q1(b, a)).
query(s).
