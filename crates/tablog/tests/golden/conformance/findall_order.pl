% findall/3 over proofs of different shapes: conjunctions, negations, shared facts.
0.5::a. 0.4::b. 0.3::c. 0.2::d.
sol(x) :- c, d.
sol(y) :- a.
sol(z) :- \+ b.
sol(w) :- b, a.
sol(y) :- d.
sol(v).
all_sols(L) :- findall(S, sol(S), L).
query(all_sols(_)).
