% Trust propagates along a cyclic network.
0.5::trusts(a, b). 0.5::trusts(b, c). 0.5::trusts(c, a). 0.5::trusts(c, d). 0.3::trusts(d, b).
0.3::seed(a). 0.2::seed(c).
informed(X) :- seed(X).
informed(Y) :- trusts(X, Y), informed(X).
query(informed(a)). query(informed(b)). query(informed(c)). query(informed(d)).
