% differs from ProbLog 2.3: problog dt has no strategy constraints (it stays home, SCORE 0.0)
% task: dt
% ensure_true forces a strategy that goes out, although every outing costs more than it
% brings on average; the least bad one is chosen.
0.3::sunny.
?::go(park).
?::go(beach).
ensure_true :- go(_).
fun :- go(park), sunny.
fun :- go(beach), sunny.
utility(fun, 4).
utility(go(park), -2).
utility(go(beach), -1.5).
