1.0::a. 0.0::b.
query(a). query(b).
