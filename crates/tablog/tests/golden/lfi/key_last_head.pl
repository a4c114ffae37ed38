% task: lfi key_last_head.ev -s 1
% ProbLog keys every head of a disjunction by the annotation of its last head: here t(_) has
% no key, so c(X) learns one value for all X, though its own annotation reads t(_, X).
item(1). item(2).
t(_, X)::c(X); t(_)::b(X) :- item(X).
