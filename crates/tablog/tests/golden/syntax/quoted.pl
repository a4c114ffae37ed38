% differs from ProbLog 2.3: ProbLog 2.3's parser rejects doubled quotes inside quoted atoms; the values follow ISO Prolog
q('hello world').
q('it''s').
q('tab\there').
q("a string").
q([]).
q('[]').
query(q(_)).
