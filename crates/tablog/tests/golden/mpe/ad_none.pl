% task: mpe
% No head of the disjunction: the "none" outcome (0.4) beats every head.
0.35::colour(red); 0.25::colour(blue).
0.7::shiny.
seen :- colour(red), shiny.
seen :- colour(blue).
evidence(seen, false).
query(colour(red)).
query(colour(blue)).
query(shiny).
