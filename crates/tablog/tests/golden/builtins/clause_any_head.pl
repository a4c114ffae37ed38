a :- b.
c :- d,e;f.
b_body_clause(X, Prob) :- clause(X,b, Prob).
a_head_clause(X, Prob) :- clause(a,X, Prob).
c_head_clause(X, Prob) :- clause(c,X, Prob).
long_body_clause(X, Prob) :- clause(X,(d,e;f), Prob).
query(b_body_clause(_,_)).
query(a_head_clause(_,_)).
query(c_head_clause(_,_)).
query(long_body_clause(_,_)).
