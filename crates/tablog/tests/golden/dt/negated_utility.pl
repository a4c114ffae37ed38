% differs from ProbLog 2.3: problog dt names the decision go_out after fun, the atom defined only by it (fun :- go_out.); the strategy and score agree
% task: dt
% A utility on a negated literal: being safe (not exposed) is worth 3.
0.4::storm.
?::go_out.
?::take_coat.
exposed :- go_out, storm, \+take_coat.
fun :- go_out.
utility(\+exposed, 3).
utility(fun, 2).
utility(take_coat, -0.5).
