a(X) :- X = "str".
query(a(_)).
d(X) :- X = 'hello world'.
query(d(_)).
e(X) :- X = [a|b].
query(e(_)).
f(X) :- X = - 1.
query(f(_)).
g(X) :- X = 1 - -1.
query(g(_)).
h(X) :- X = f(-).
query(h(_)).
i(X) :- X = (a :- b, c).
query(i(_)).
k(X) :- X = 'A'.
query(k(_)).
l(X) :- X = [].
query(l(_)).
n(X) :- X is -(3).
query(n(_)).
o(X) :- X is 3.0 * 2.
query(o(_)).
