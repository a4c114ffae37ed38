% differs from ProbLog 2.3: problog dt stops with KeyError: choice(11,3,act(1,wait)) on these decision ADs
% task: dt
% The placement plan of examples/placement_dt.pl with its decision ADs written out per step.

step(1).
step(2).

?::act(1, push); ?::act(1, tap); ?::act(1, grasp); ?::act(1, wait).
?::act(2, push); ?::act(2, tap); ?::act(2, grasp); ?::act(2, wait).

at(0, far).
0.6::moves(S, closer); 0.3::moves(S, same); 0.1::moves(S, past) :- step(S), act(S, push).
0.3::moves(S, closer); 0.7::moves(S, same) :- step(S), act(S, tap).
0.8::moves(S, closer); 0.2::moves(S, same) :- step(S), act(S, grasp).
moves(S, same) :- step(S), act(S, wait).

closer(far, near).
closer(near, next_to).
closer(next_to, next_to).

at(S, P) :- step(S), S0 is S - 1, at(S0, P0), moves(S, closer), closer(P0, P).
at(S, P) :- step(S), S0 is S - 1, at(S0, P), moves(S, same).
at(S, far) :- step(S), S0 is S - 1, at(S0, _), moves(S, past).

0.4::toppled :- step(S), act(S, push), S0 is S - 1, at(S0, near).

goal :- at(2, next_to).

utility(goal, 10).
utility(toppled, -6).
utility(act(S, grasp), -1.5) :- step(S).
utility(act(S, push), -0.5) :- step(S).
utility(act(S, tap), -0.2) :- step(S).
