% Nested inference: a decision rule that compares conditional probabilities (printed rounded:
% the 15th decimal of a subquery result depends on the circuit's summation order).
0.2::flu. 0.1::covid.
0.7::fever :- flu.
0.9::fever :- covid.
0.6::cough :- covid.
0.3::cough :- flu.
p_covid(P) :- subquery(covid, Q, [fever, cough]), P is round(Q * 10000) / 10000.
p_flu(P) :- subquery(flu, Q, [fever, cough]), P is round(Q * 10000) / 10000.
more_likely(covid) :- p_covid(C), p_flu(F), C > F.
more_likely(flu) :- p_covid(C), p_flu(F), C =< F.
query(p_covid(_)).
query(p_flu(_)).
query(more_likely(_)).
