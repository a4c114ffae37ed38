a('abc).
query(a(_)).
