% task: lfi key_in_body.ev -s 1
% Key variables bound only by the body: one parameter per item. keep is one atom with three
% noisy-or causes (one per key), seen true once and false once, so each learns 1 - 0.5^(1/3).
% t(_, X)::unseen(X) is never reached: it keeps its start under its unkeyed name.
item(1). item(2). item(3).
t(_, I)::pick(I) :- item(I).
t(0.5, I)::keep :- item(I).
t(_, X)::unseen(X) :- item(X).
