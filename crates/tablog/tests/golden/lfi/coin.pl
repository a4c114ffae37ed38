% task: lfi coin.ev -s 1
% Fixed and random start values, a first-order AD, a parameter keyed by t(_, C).
t(0.5)::heads1.
t(_)::heads2.
someHeads :- heads1.
someHeads :- heads2.
t(_)::color(X, red); t(_)::color(X, blue) :- ball(X).
ball(1). ball(2). ball(3).
t(_, C)::likes(X, C) :- ball(X), color(X, C).
