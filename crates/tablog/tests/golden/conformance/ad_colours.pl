% Annotated disjunctions with variables: coloured balls drawn from urns.
ball(b1, urn1). ball(b2, urn1). ball(b3, urn2).
0.6::colour(B, red); 0.4::colour(B, green) :- ball(B, urn1).
0.2::colour(B, red); 0.3::colour(B, green); 0.5::colour(B, blue) :- ball(B, urn2).
same_colour(X, Y) :- ball(X, _), ball(Y, _), X @< Y, colour(X, C), colour(Y, C).
any_same :- same_colour(_, _).
query(colour(b3, _)).
query(same_colour(_, _)).
query(any_same).
evidence(colour(b1, red)).
