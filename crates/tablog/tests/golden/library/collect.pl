:- use_module(library(collect)).
:- use_module(library(lists)).
:- use_module(library(aggregate)).
person(a). person(b). person(c).
salary(a, 1000). salary(b, 1200). salary(c, 800).
dept(a, da). dept(b, da). dept(c, db).
collect_avg(CodeBlock, GroupBy, AggVar, AggRes) :- aggregate(avg, AggVar, GroupBy, CodeBlock, (GroupBy, AggRes)).
ds(Dept, Avg) :- ( person(X), salary(X, S), dept(X, Dept) ) => Dept / avg(S, Avg).
query(ds(D, S)).
dl(Dept, L) :- ( person(X), salary(X, S), dept(X, Dept) ) => Dept / list(S, L).
query(dl(D, L)).
al(A) :- ( person(X), salary(X, S) ) => avg(S, A).
query(al(_)).
