% A vanilla meta-interpreter over clause/2, on a probabilistic program.
0.3::a. 0.4::b.
p :- a.
p :- b, q.
q.
solve(true).
solve((A, B)) :- solve(A), solve(B).
solve(G) :- G \= true, G \= (_, _), predicate_property_user(G), clause(G, B), solve(B).
solve(G) :- prob_fact(G), call(G).
predicate_property_user(p).
predicate_property_user(q).
prob_fact(a). prob_fact(b).
query(solve(p)).
