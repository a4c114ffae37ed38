:- use_module(library(aggregate)).
person(a). person(b). person(c).
salary(a, 10). salary(b, 20). salary(c, 40).
dept(a, d1). dept(b, d1). dept(c, d2).
0.5::works(a). 0.5::works(b). works(c).
total(D, sum<S>) :- person(X), works(X), salary(X, S), dept(X, D).

av(avg<S>) :- salary(_, S).
query(total(_, _)).

query(av(_)).
mx(D, max<S>) :- salary(X, S), dept(X, D).
mn(min<S>) :- salary(_, S).
query(mx(_, _)). query(mn(_)).
