% task: lfi ad_normalised_no_none.ev -s 1
% Once the AD is normalised its heads take all the mass: the third example, where neither
% head of the instance S = T = 1 holds, becomes impossible and is skipped, as ProbLog finds it
% (a head within rounding of all that is left takes exactly all of it).
d(1).
d(2).
d(3).
t(_)::red(S); t(_)::blue(T) :- S = T, between(1,2,S).
