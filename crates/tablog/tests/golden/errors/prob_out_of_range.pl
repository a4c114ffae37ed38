1.3::a.
query(a).
