% Smokers with cancer risk; evidence on observed cancer, queries on smoking.
person(a). person(b). person(c). person(d).
knows(a, b). knows(b, c). knows(c, a). knows(c, d). knows(d, b).
0.2::smokes_by_nature(X) :- person(X).
0.4::peer(X, Y) :- knows(X, Y).
smokes(X) :- smokes_by_nature(X).
smokes(X) :- knows(X, Y), peer(X, Y), smokes(Y).
0.3::cancer(X) :- smokes(X).
0.01::cancer(X) :- person(X).
evidence(cancer(a)).
evidence(cancer(d), false).
query(smokes(X)) :- person(X).
