% A Markov chain over three states, four steps.
0.5::next(T, a, a); 0.3::next(T, a, b); 0.2::next(T, a, c).
0.1::next(T, b, a); 0.6::next(T, b, b); 0.3::next(T, b, c).
0.0::next(T, c, a); 0.2::next(T, c, b); 0.8::next(T, c, c).
at(0, a).
at(T, S) :- T > 0, T < 5, P is T - 1, at(P, R), next(P, R, S).
query(at(4, _)).
evidence(at(2, b)).
