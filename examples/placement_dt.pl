% A two-step placement plan in DTProbLog (the shape of the seed paper's planner): at each
% step the robot picks exactly one basic action for the cube — push, tap or grasp — or waits;
% each action has uncertain effects on where the cube ends up. The goal is the cube next to
% the cylinder at the end; every action costs a little and knocking the cylinder over is bad.
%
%   tablog dt examples/placement_dt.pl

step(1).
step(2).

% One action per step (a decision AD: exactly one head is chosen).
?::act(S, push); ?::act(S, tap); ?::act(S, grasp); ?::act(S, wait) :- step(S).

% Where the cube is: far (start), near, next_to the cylinder.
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

% Pushing when the cube is already near may topple the cylinder.
0.4::toppled :- step(S), act(S, push), S0 is S - 1, at(S0, near).

goal :- at(2, next_to).

utility(goal, 10).
utility(toppled, -6).
utility(act(S, grasp), -1.5) :- step(S).
utility(act(S, push), -0.5) :- step(S).
utility(act(S, tap), -0.2) :- step(S).
