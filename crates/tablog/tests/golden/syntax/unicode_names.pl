% Names in any script, as ProbLog reads them: an atom starts with a lowercase letter, a
% variable with an uppercase one; both print without quotes.
p(café).
p(naïve).
0.4::p(ελλάδα).
q(X) :- p(X).
r(Éric) :- Éric = été.
query(q(_)).
query(r(_)).
