% The same with var/1 and nonvar/1 guards, and the call wrapped in rules.
0.3::x.
0.6::y.
r(A,_) :- var(A), x, A = k.
r(_,B) :- var(B), y, B = k.
both(A,B) :- nonvar(A), nonvar(B), A == k, B == k.
both(A,B) :- r(A,B), both(A,B).
s :- both(_,_).
t :- both(k,_).
query(s).
query(t).
