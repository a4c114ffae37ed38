% differs from ProbLog 2.3: ProbLog 2.3's library(aggregate) has no count/2 (UnknownClause)
:- use_module(library(aggregate)).
dept(a, d1). dept(b, d1). dept(c, d2).
cnt(D, count<X>) :- dept(X, D).
query(cnt(_, _)).
