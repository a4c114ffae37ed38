% task: lfi ad_body_bound.ev -s 1
% Head variables bound by the body (S = T): each ground instance names both heads, so blue(2) and the false blue(1) count for the instances S = T = 2 and 1.
t(_)::red(S); t(_)::blue(T) :- S = T, between(1,2,S).
