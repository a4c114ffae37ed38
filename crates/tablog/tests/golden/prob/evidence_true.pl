0.3::burglary. 0.2::earthquake.
0.9::alarm :- burglary.
0.8::alarm :- earthquake.
evidence(alarm, true).
query(burglary). query(earthquake).
