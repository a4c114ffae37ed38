% task: lfi ad_body_bound3.ev -s 1
% Three heads tied by the body (X = Y, Y = Z).
t(_)::a(X,X); t(_)::b(Y,Y); t(_)::c(Z) :- X = Y, Y = Z, between(1,3,Z).
