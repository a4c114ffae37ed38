% task: dt
% Two rounds; in each, play or not and bet heads or tails (a decision AD per round).
% Playing costs 1; a correct bet while playing pays 3.
round(1). round(2).
0.4::heads(1).
0.6::heads(2).
?::play(R) :- round(R).
?::bet(R, heads); ?::bet(R, tails) :- round(R).
won(R) :- play(R), bet(R, heads), heads(R).
won(R) :- play(R), bet(R, tails), \+heads(R).
utility(play(R), -1) :- round(R).
utility(won(R), 3) :- round(R).
