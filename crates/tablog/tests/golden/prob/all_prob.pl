0.3::a(1). 0.4::a(2). a(3).
f(L) :- all(A, a(A), L).
query(f(L)).
h(L) :- all(A, b(A), L).
b(_) :- fail.
query(h(L)).
