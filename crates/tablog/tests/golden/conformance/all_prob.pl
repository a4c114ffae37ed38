0.6::likes(ann, tea). 0.3::likes(ann, coffee). 0.8::likes(bob, tea).
drinks(P, L) :- all(D, likes(P, D), L).
query(drinks(ann, _)).
query(drinks(bob, _)).
