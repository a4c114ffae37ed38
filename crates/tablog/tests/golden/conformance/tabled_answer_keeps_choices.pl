% A non-ground call whose answers bind the arguments one at a time, with `==` tests: the answer both(k,k) of both(_,_) needs x and y (a ground call both(k,k) elsewhere is certain, but its derivations are not the general call's).
0.3::x.
0.6::y.
r(A,_) :- x, A = k.
r(_,B) :- y, B = k.
both(A,B) :- A == k, B == k.
both(A,B) :- r(A,B), both(A,B).
query(both(_,_)).
