% differs from ProbLog 2.3: ProbLog has no '$choice'/5; tablog refuses a call of its internal choice goal built at run time
q :- G =.. ['$choice', a, 0, [0.5], [], p], call(G).
query(q).
