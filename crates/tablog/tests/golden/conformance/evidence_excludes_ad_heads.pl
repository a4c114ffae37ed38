% Evidence that a head of an annotated disjunction holds makes its other heads false, so the
% answers of a non-ground query that need them are left out, as ProbLog 2.3's evidence
% propagation leaves them out: p(a) and q(a) after evidence(p(c), true); u(a) and u(c) after
% evidence on r, derived from u(b) (with the derived evidence, ProbLog reports the other
% heads with 0 in a later query that reaches them again; tablog leaves them out there too,
% see docs/conformance.md).
0.2::p(a); 0.4::p(c).
0.3::u(a); 0.3::u(b); 0.4::u(c).
q(X) :- p(X).
r :- u(b).
evidence(p(c), true).
evidence(r, true).
query(p(_)). query(q(_)). query(u(_)).
