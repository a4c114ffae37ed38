% Evidence on one head of an annotated disjunction.
0.2::colour(red); 0.3::colour(green); 0.5::colour(blue).
0.9::seen_warm :- colour(red).
0.4::seen_warm :- colour(green).
0.1::seen_warm :- colour(blue).
evidence(seen_warm).
evidence(colour(blue), false).
query(colour(_)).
