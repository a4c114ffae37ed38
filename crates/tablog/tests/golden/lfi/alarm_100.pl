% task: lfi alarm_100.ev -s 1 -n 50
% LFI: alarm network, tunable CPTs, 100 examples in the .ev file
person(john).
person(mary).
person(ann).
t(_)::burglary.
t(_)::earthquake.
t(_)::alarm :- burglary, earthquake.
t(_)::alarm :- burglary, \+earthquake.
t(_)::alarm :- \+burglary, earthquake.
t(_)::alarm :- \+burglary, \+earthquake.
t(_)::calls(X) :- person(X), alarm.
t(_)::calls(X) :- person(X), \+alarm.
