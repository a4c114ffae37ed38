% differs from ProbLog 2.3: ProbLog 2.3 has no term_to_atom/2 (UnknownClause); a bonus
q1(A) :- term_to_atom(f(x, 'b c', [1,2]), A).
q2(T) :- term_to_atom(T, 'g(1, Y)').
q3(X) :- atom_concat(X, def, abcdef).
q4(A) :- atom_chars(A, [h, i]).
query(q1(_)). query(q2(_)). query(q3(_)). query(q4(_)).
