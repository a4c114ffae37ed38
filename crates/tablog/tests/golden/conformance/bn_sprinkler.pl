% The sprinkler network with annotated disjunctions for a three-valued weather.
0.5::weather(sunny); 0.3::weather(cloudy); 0.2::weather(rainy).

0.1::sprinkler :- weather(sunny).
0.4::sprinkler :- weather(cloudy).
0.01::sprinkler :- weather(rainy).

0.9::rain :- weather(rainy).
0.4::rain :- weather(cloudy).

0.99::wet :- sprinkler, rain.
0.9::wet :- sprinkler, \+ rain.
0.9::wet :- \+ sprinkler, rain.

evidence(wet).
query(weather(_)).
query(sprinkler).
query(rain).
