% Six components, each faulty with probability 0.1. Each has a sensor that fires when its
% component is faulty and the fault is detected (0.9), or by noise (0.01). All six sensors
% fired: evidence of probability about 1e-6, so rejection sampling accepts almost nothing.
%   tablog examples/rare_evidence.pl                                  exact: 0.90918264
%   tablog sample --estimate --method mh -N 20000 examples/rare_evidence.pl
%   tablog sample --estimate --method likelihood -N 20000 examples/rare_evidence.pl
component(c1). component(c2). component(c3).
component(c4). component(c5). component(c6).
0.1::fault(C) :- component(C).
0.9::detects(C) :- component(C).
0.01::noise(C) :- component(C).
fires(C) :- fault(C), detects(C).
fires(C) :- noise(C).
evidence(fires(c1)). evidence(fires(c2)). evidence(fires(c3)).
evidence(fires(c4)). evidence(fires(c5)). evidence(fires(c6)).
query(fault(c1)).
query(fault(c6)).
