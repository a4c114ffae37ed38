% task: dt
% Viral marketing on four people (a trust chain with one shortcut): marketing costs 2,
% a sale brings 5, a marketed person buys with probability 0.3, a friend's purchase
% convinces with probability 0.4.
person(ingo). person(theo). person(angelika). person(bernd).

trusts(ingo, theo).
trusts(theo, ingo).
trusts(theo, angelika).
trusts(angelika, bernd).
trusts(bernd, ingo).

?::marketed(P) :- person(P).
0.3::buy_from_marketing(P) :- person(P).
0.4::buy_from_trust(P, Q) :- trusts(P, Q).

buys(P) :- marketed(P), buy_from_marketing(P).
buys(P) :- trusts(P, Q), buy_from_trust(P, Q), buys(Q).

utility(buys(P), 5) :- person(P).
utility(marketed(P), -2) :- person(P).
