0.3::a(1).
a(2) :- b.
b.
0.2::c; 0.5::d.
q1(B) :- clause(a(2), B).
q2(H, B) :- clause(a(H), B).
q3(P) :- clause(a(1), true, P).
q4(H, B, P) :- clause(a(H), B, P).
query(q1(_)). query(q2(_,_)). query(q3(_)). query(q4(_,_,_)).
