% A Bayesian network with evidence: Pearl's burglary alarm, with two neighbours who may call.
%
% Shows: probabilistic facts, probabilistic clauses encoding conditional probability tables
% (with negation for the "false" parent rows), evidence true/false, and several queries answered
% from one compiled circuit.
%
%   tablog examples/alarm.pl

0.1::burglary.
0.2::earthquake.

0.95::alarm :- burglary, earthquake.
0.90::alarm :- burglary, \+earthquake.
0.30::alarm :- \+burglary, earthquake.
0.01::alarm :- \+burglary, \+earthquake.

person(john). person(mary).
0.9::calls(X) :- person(X), alarm.
0.05::calls(X) :- person(X), \+alarm.

evidence(calls(john), true).
evidence(calls(mary), false).

query(burglary).
query(earthquake).
query(alarm).
