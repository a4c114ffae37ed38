% differs from ProbLog 2.3: problog dt -s local refuses decision ADs ("Local search does not support constraints")
% task: dt local
% The placement plan of placement.pl under local search. Its score 0.0 is not a bug but a
% local optimum: the search starts from the first head of each decision AD (push at step 1;
% the heads of step 2 are none, as act(2, wait) is irrelevant and not ground), moves to
% wait (EU 0), and from wait/none every single change costs without reaching the goal, which
% needs an action at both steps (grasp/grasp: 3.4, the exact optimum in placement.expected).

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
