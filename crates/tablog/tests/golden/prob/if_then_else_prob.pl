% differs from ProbLog 2.3: ProbLog 2.3 has no ->/2 or *->/2 in bodies (UnknownClause); values checked by hand: p = 0.3*0.6 + 0.7*0.4
0.3::a. 0.6::b.
0.5::c(1). 0.5::c(2).
p :- (a -> b ; \+b).
q(X) :- (c(X) -> true ; X = 0).
r(X) :- (c(X) *-> true ; X = 0).
s :- (b -> fail ; true).
query(p). query(q(_)). query(r(_)). query(s).
