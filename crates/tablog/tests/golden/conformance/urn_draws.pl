% Draws with replacement from an urn with weighted colours, counted by findall.
:- use_module(library(lists)).
0.5::draw(I, red); 0.3::draw(I, blue); 0.2::draw(I, white) :- between(1, 3, I).
reds(N) :- findall(I, draw(I, red), L), length(L, N).
no_white :- \+ (between(1, 3, I), draw(I, white)).
query(reds(_)).
query(no_white).
