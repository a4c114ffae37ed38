0.3::a(X).
query(a(X)).
