% A derivation that needs an atom and its negation is none, also where a rule with one body
% stands between them (p1(X) :- p0(X). makes \+ p1(a), p0(a) contradictory): ProbLog 2.3's
% formula has no node of its own for such a rule's head, so it leaves the answer out; tablog
% uses the body's literal for it likewise (p2(a) and p3(a,a) are not reported).
0.4::p0(a); 0.1::p0(b).
p0(c).
p1(X) :- p0(X), true, p0(X).
p2(X) :- dom(X), \+ p1(X), p0(X).
q(X) :- \+ p0(X).
p3(X, Y) :- dom(X), dom(Y), p0(X), q(Y), X = Y.
dom(a). dom(b). dom(c).
query(p2(_)). query(p3(_, _)). query(p1(_)).
