0.3::burglary. 0.1::earthquake.
0.9::alarm :- burglary.
0.5::alarm :- earthquake.
post(P) :- subquery(burglary, P, [alarm]).
prior(P) :- subquery(alarm, P).
likely :- subquery(burglary, P, [alarm]), P > 0.5.
query(post(_)).
query(prior(_)).
query(likely).
