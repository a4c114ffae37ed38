% task: dt
% Utilities computed in the rule body: each bet costs its stake, a won bet pays 12.
option(w1, 5).
option(w2, 7).
option(w3, 10).
?::bet(W, C) :- option(W, C).
0.8::win(w1).
0.5::win(w2).
0.3::win(w3).
gain(W) :- bet(W, _), win(W).
utility(bet(W, C), U) :- option(W, C), U is -C.
utility(gain(W), 12) :- option(W, _).
