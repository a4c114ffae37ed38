% A head aggregate inside a scope (library(scope)): the scoped predicate aggregates as a plain one.
:- use_module(library(lists)).
:- use_module(library(aggregate)).
:- use_module(library(scope)).
scope1:salary(it, 100).
scope1:salary(it, 200).
0.5::scope1:salary(hr, 50).
scope1:salary(hr, 70).
scope1:dept_salary(D, sum<S>) :- scope1:salary(D, S).
query(scope1:dept_salary(_, _)).
query(scope1:dept_salary(it, _)).
rich(D) :- scope1:dept_salary(D, S), S > 100.
query(rich(_)).
