% Recursion whose SCC re-runs skip the derivations an earlier run found (semi-naive
% evaluation, ground/engine/semi_naive.rs): a non-linear closure over a probabilistic cyclic
% graph, a closure whose recursive call comes before a builtin that filters, one whose last
% call is not the recursive one, and mutual recursion with arithmetic.
%
% ProbLog 2.3 agrees on r/2, s/2 and reach_even/2 (checked with scripts/check_against_problog.py
% on each part alone). On the non-linear p/2 it did not finish in 300 s; its three values are by
% hand: p(1,4) = 0.6*0.5*0.4 = 0.12, p(4,1) = 0.3*0.5*0.7 = 0.105, and
% p(2,2) = 0.5 * (1 - (1 - 0.7*0.6) * (1 - 0.4*0.3)) = 0.2448.
0.6::f(1,2). 0.5::f(2,3). 0.7::f(3,1). 0.4::f(3,4). 0.3::f(4,2).
p(X,Y) :- f(X,Y).
p(X,Y) :- p(X,Z), p(Z,Y).
query(p(1,4)).
query(p(4,1)).
query(p(2,2)).

0.6::e(1,2). 0.5::e(2,3). 0.7::e(3,1). 0.4::e(3,4). 0.3::e(4,2). 0.8::e(4,5). 0.2::e(5,1).
r(X,Y) :- e(X,Y).
r(X,Y) :- r(X,Z), e(Z,Y), Y \== X.
query(r(1,4)).
query(r(4,1)).

s(X,Y) :- e(X,Y).
s(X,Y) :- s(Z,Y), e(X,Z).
query(s(5,3)).

0.5::step(a,b). 0.5::step(b,a). 0.5::step(b,c). 0.5::step(c,a).
ev(X,X,0).
ev(X,Y,N) :- N < 6, step(X,Z), N1 is N + 1, od(Z,Y,N1).
od(X,Y,N) :- N < 6, step(X,Z), N1 is N + 1, ev(Z,Y,N1).
od(X,Y,N) :- N < 6, step(X,Y), N >= 0.
reach_even(X,Y) :- ev(X,Y,0).
query(reach_even(a,c)).
query(reach_even(b,b)).
