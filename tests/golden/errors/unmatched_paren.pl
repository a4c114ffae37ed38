a :- b(.
query(a).
