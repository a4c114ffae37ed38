% task: mpe
% Annotated disjunctions with bodies, chained: the later heads of a chosen disjunction do not
% count, an unchosen one takes its "none" probability.
0.6::weather(sun); 0.3::weather(rain).
0.5::go(park); 0.2::go(museum) :- weather(sun).
0.1::go(park); 0.7::go(museum) :- weather(rain).
0.9::happy :- go(park).
0.4::happy :- go(museum).
evidence(happy).
query(weather(sun)).
query(weather(rain)).
query(go(park)).
query(go(museum)).
