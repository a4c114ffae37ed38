% Random colouring of a small graph, conditioned on a proper colouring.
node(1). node(2). node(3). node(4).
edge(1, 2). edge(2, 3). edge(3, 4). edge(4, 1). edge(1, 3).
1/3::colour(N, r); 1/3::colour(N, g); 1/3::colour(N, b) :- node(N).
conflict :- edge(X, Y), colour(X, C), colour(Y, C).
proper :- \+ conflict.
evidence(proper).
query(colour(2, _)).
query(colour(4, r)).
same_24 :- colour(2, C), colour(4, C).
query(same_24).
