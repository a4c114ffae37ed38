query(X).
