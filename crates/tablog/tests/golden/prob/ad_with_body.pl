0.6::rain.
0.7::wet; 0.2::damp :- rain.
0.1::wet; 0.1::damp :- \+rain.
query(wet). query(damp).
