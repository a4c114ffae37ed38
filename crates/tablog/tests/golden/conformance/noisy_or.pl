% Noisy-or of diseases causing symptoms, with a leak.
0.1::flu. 0.05::cold. 0.01::measles.
0.01::leak(fever).
causes(flu, fever, 0.8). causes(cold, fever, 0.3). causes(measles, fever, 0.9).
causes(measles, rash, 0.95). causes(cold, cough, 0.7). causes(flu, cough, 0.5).
disease(flu) :- flu.
disease(cold) :- cold.
disease(measles) :- measles.
P::symptom_via(D, S) :- causes(D, S, P).
symptom(S) :- disease(D), symptom_via(D, S).
symptom(S) :- leak(S).
evidence(symptom(fever)).
evidence(symptom(cough), false).
query(flu). query(cold). query(measles). query(symptom(rash)).
