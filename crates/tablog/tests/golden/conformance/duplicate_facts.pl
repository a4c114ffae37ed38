% The same probabilistic fact twice is two independent causes (noisy-or).
0.3::rain.
0.4::rain.
0.2::p(1). 0.5::p(1). 0.6::p(2).
any_p :- p(_).
query(rain).
query(p(1)).
query(any_p).
