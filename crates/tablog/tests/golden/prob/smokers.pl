person(1). person(2). person(3).
friend(1,2). friend(2,1). friend(2,3). friend(3,1).
0.3::stress(X) :- person(X).
0.2::influences(X,Y) :- person(X), person(Y).
smokes(X) :- stress(X).
smokes(X) :- friend(X,Y), influences(Y,X), smokes(Y).
0.4::asthma(X) :- smokes(X).
evidence(asthma(1), true).
query(smokes(X)) :- person(X).
