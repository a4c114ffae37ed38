p(1). p(2).
0.5::q(X) :- p(X).
none :- \+ q(_).
query(none).
