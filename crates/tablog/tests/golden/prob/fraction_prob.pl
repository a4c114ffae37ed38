1/3::a.
2/3::b.
query(a). query(b).
