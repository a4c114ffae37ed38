0.3::a(X).
query(a(1)). query(a(foo)).
