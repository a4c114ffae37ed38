% Burglary and earthquake with several houses sharing the earthquake.
house(h1). house(h2). house(h3).
0.05::earthquake.
0.1::burglary(H) :- house(H).
0.95::alarm(H) :- burglary(H).
0.3::alarm(H) :- earthquake, house(H).
0.9::report(H) :- alarm(H).
evidence(report(h1)).
evidence(report(h2)).
evidence(report(h3), false).
query(earthquake).
query(burglary(H)) :- house(H).
