0.3::p(1).
holds(G, X) :- call(G, X).
query(holds(p, 1)).
