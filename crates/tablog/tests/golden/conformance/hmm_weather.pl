% A hidden Markov model: weather states emit observations.
0.6::start(rain); 0.4::start(sun).
0.7::trans(T, rain, rain); 0.3::trans(T, rain, sun).
0.4::trans(T, sun, rain); 0.6::trans(T, sun, sun).
0.1::emit(T, rain, walk); 0.4::emit(T, rain, shop); 0.5::emit(T, rain, clean).
0.6::emit(T, sun, walk); 0.3::emit(T, sun, shop); 0.1::emit(T, sun, clean).

state(0, S) :- start(S).
state(T, S) :- T > 0, T1 is T - 1, state(T1, S1), trans(T1, S1, S).
obs(T, O) :- state(T, S), emit(T, S, O).

evidence(obs(0, walk)).
evidence(obs(1, shop)).
evidence(obs(2, clean)).
query(state(2, rain)).
query(state(2, sun)).
query(state(0, rain)).
