0.5::edge(1,2).
p :- egde(1,2).
query(p).
