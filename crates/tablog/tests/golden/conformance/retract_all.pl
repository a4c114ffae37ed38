:- use_module(library(assert)).
item(1). item(2). item(3).
count(N) :- findall(X, item(X), L), length(L, N).
wipe(N) :- retractall(item(_)), count(N).
query(count(_)).
query(wipe(_)).
