0.3::a(1). 0.4::a(2).
f(L) :- findall(A, a(A), L).
query(f(L)).
query(f([1,2])).
query(f([X,Y])).
g(N) :- findall(A, a(A), L), length(L, N).
query(g(N)).
