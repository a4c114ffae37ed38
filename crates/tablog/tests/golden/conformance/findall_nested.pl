0.6::p(1). 0.3::p(2). 0.5::q(2). 0.7::q(3).
r(X) :- p(X).
r(X) :- q(X).
pairs(L) :- findall(X-Y, (r(X), r(Y), X < Y), L).
query(pairs(_)).
