% A diagnostic network with evidence on several symptoms and a test result.
0.01::tb.
0.1::smoker.
0.05::lung_cancer :- smoker.
0.005::lung_cancer :- \+ smoker.
0.3::bronchitis :- smoker.
0.1::bronchitis :- \+ smoker.
either :- tb.
either :- lung_cancer.
0.98::xray :- either.
0.05::xray :- \+ either.
0.9::dyspnea :- either, bronchitis.
0.7::dyspnea :- either, \+ bronchitis.
0.8::dyspnea :- \+ either, bronchitis.
0.1::dyspnea :- \+ either, \+ bronchitis.
evidence(xray).
evidence(dyspnea).
query(tb). query(lung_cancer). query(bronchitis). query(smoker).
