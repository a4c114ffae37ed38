% A negative head literal: whenever the clause fires, a is false.
0.8::a.
0.3::\+a :- b.
0.6::b.
c :- a.
query(a).
query(c).
