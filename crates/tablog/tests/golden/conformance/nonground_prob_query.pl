0.5::p(_).
query(p(a)).
query(p(b)).
