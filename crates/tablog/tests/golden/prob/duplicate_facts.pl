% duplicate probabilistic facts are independent
0.4::a. 0.4::a.
query(a).
