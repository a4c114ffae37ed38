% A probabilistic context-free grammar over short sentences.
0.6::rule(s, [np, vp]); 0.4::rule(s, [vp]).
0.5::rule(np, [det, n]); 0.5::rule(np, [n]).
0.7::rule(vp, [v, np]); 0.3::rule(vp, [v]).
word(det, the). word(n, dog). word(n, cat). word(v, sees). word(v, runs).

parse(Cat, [W|R], R) :- word(Cat, W).
parse(Cat, S, R) :- rule(Cat, Body), parse_all(Body, S, R).
parse_all([], S, S).
parse_all([C|Cs], S, R) :- parse(C, S, M), parse_all(Cs, M, R).
sentence(S) :- parse(s, S, []).

query(sentence([the, dog, sees, the, cat])).
query(sentence([dog, runs])).
query(sentence([runs])).
