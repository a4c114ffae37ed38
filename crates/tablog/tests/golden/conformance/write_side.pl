0.5::a.
p :- writeln(checking), a, write(found), nl.
query(p).
