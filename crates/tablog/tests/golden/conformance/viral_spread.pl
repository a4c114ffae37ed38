% Information spreading in a small network with trust and forgetting.
person(p1). person(p2). person(p3). person(p4). person(p5).
follows(p2, p1). follows(p3, p1). follows(p4, p2). follows(p4, p3). follows(p5, p4). follows(p1, p5).
0.4::shares(P) :- person(P).
0.6::sees(X, Y) :- follows(X, Y).
heard(p1).
heard(X) :- follows(X, Y), heard(Y), shares(Y), sees(X, Y).
query(heard(P)) :- person(P).
