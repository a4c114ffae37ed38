% subquery/2 on control goals and on goals without answers: true is certain, fail and false
% and a goal with no derivation have probability 0 (the goal left as given).
0.3::x.
q :- fail.
r(1) :- fail.
s(t, P) :- subquery(true, P).
s(f, P) :- subquery(fail, P).
s(false, P) :- subquery(false, P).
s(no_answer, P) :- subquery(q, P).
s(no_answers, P) :- subquery(r(_), P).
s(negated, P) :- subquery(\+ x, P).
query(s(_, _)).
