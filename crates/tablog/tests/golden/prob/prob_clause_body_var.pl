% each ground instance of the body-only variable Y is its own choice
q(1). q(2).
0.3::a :- q(_).
query(a).
