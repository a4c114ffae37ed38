edge(a,b). edge(b,c).
path(X,Y) :- edge(X,Y).
path(X,Y) :- edge(X,Z), path(Z,Y).
query(path(a,c)). query(path(c,a)).
