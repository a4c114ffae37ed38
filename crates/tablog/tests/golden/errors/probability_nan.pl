% A computed probability that is NaN is an invalid value (not an unset learnable parameter).
P::a :- P is nan.
query(a).
