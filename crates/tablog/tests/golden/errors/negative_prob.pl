-0.2::a.
query(a).
