% differs from ProbLog 2.3: ProbLog tries to build the list and runs out of memory; tablog refuses a term of more than 10 million elements at once
a :- length(L, 9223372036854775807), L = [_|_].
query(a).
