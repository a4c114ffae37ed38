% task: lfi rules.csv -s 3
% Tunable rules over several instances, examples as a CSV table (empty = not observed).
item(1). item(2). item(3).
t(_)::heavy(X) :- item(X).
t(_)::moves(X) :- item(X), \+heavy(X).
t(0.1)::moves(X) :- item(X), heavy(X).
t(_)::noisy(X) :- moves(X).
