query(foo).
