% Atoms the program writes only in quotes they do not need print with those quotes, as
% ProbLog 2.3 prints them (numbers and names checked with `problog`).
0.4::cmp('<').
0.5::op('+').
0.3::person('ann').
0.6::person(bob).
likes(X) :- person(X), X = 'ann'.
show :- write(pair('ann', 'b c')), nl.
query(cmp(_)).
query(op(_)).
query(person(_)).
query(likes(_)).
query(show).
