% task: lfi keys2.ev -s 1
% A parameter keyed by two variables: one learned value per (colour, size) pair.
col(o1, red). col(o2, red). col(o3, blue). col(o4, red).
size(o1, big). size(o2, small). size(o3, big). size(o4, big).
t(0.5, C, S)::heavy(O, C, S) :- col(O, C), size(O, S).
