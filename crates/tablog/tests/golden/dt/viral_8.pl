% task: dt
% Viral marketing (the DTProbLog tutorial's social network of eight people): whom to
% market to, when marketing costs 3 and every customer who buys brings 5.
person(bernd). person(ingo). person(theo). person(angelika).
person(guy). person(martijn). person(laura). person(kurt).

trusts(X, Y) :- trusts_directed(X, Y).
trusts(X, Y) :- trusts_directed(Y, X).

trusts_directed(bernd, ingo).
trusts_directed(ingo, theo).
trusts_directed(theo, angelika).
trusts_directed(bernd, martijn).
trusts_directed(ingo, angelika).
trusts_directed(martijn, guy).
trusts_directed(guy, theo).
trusts_directed(guy, angelika).
trusts_directed(laura, ingo).
trusts_directed(kurt, bernd).

?::marketed(P) :- person(P).

0.4::buy_from_marketing(_).
0.3::buy_from_trust(_, _).

buys(X) :- marketed(X), buy_from_marketing(X).
buys(X) :- trusts(X, Y), buy_from_trust(X, Y), buys(Y).

utility(buys(P), 5) :- person(P).
utility(marketed(P), -3) :- person(P).
