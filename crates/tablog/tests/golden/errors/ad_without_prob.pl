0.5::a; b.
query(a).
