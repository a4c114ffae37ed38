0.1::burglary. 0.2::earthquake.
0.95::alarm :- burglary, earthquake.
0.9::alarm :- burglary, \+earthquake.
0.3::alarm :- \+burglary, earthquake.
0.05::alarm :- \+burglary, \+earthquake.
person(john). person(mary).
0.9::calls(X) :- person(X), alarm.
0.05::calls(X) :- person(X), \+alarm.
evidence(calls(john), true). evidence(calls(mary), false).
query(burglary). query(earthquake). query(alarm).
