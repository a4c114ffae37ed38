% differs from ProbLog 2.3: problog dt has no strategy constraints (ensure_false is an ordinary atom there; it goes to the beach and the cinema, SCORE 6.4)
% task: dt
% A strategy constraint as a rule: at most one outing. Without it the best strategy goes
% to the beach and the cinema.
0.6::sunny.
?::go(park).
?::go(cinema).
?::go(beach).
ensure_false :- go(X), go(Y), X @< Y.
outdoor_fun :- go(beach), sunny.
outdoor_fun :- go(park), sunny.
utility(outdoor_fun, 6).
utility(go(cinema), 3).
utility(go(park), -0.5).
utility(go(beach), -0.2).
