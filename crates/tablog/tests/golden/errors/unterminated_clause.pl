0.5::a.
query(a)
