p(1). p(2). p(3).
0.5::h(X) :- p(X).
any :- h(_).
query(h(2)). query(any).
