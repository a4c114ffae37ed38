X is 1 + 2.
query(a).
