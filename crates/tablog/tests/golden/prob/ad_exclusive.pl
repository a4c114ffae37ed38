0.5::x(a); 0.5::x(b).
both :- x(a), x(b).
query(both).
