% Query and evidence rules whose bodies are probabilistic: the body only says which terms are asked, as in ProbLog (an evidence rule's answers are all evidence).
0.1::appears(i1,t1).
0.4::appears(i2,t1).
item(i3).
0.5::bid(i1).
bidding(I,T,yes) :- appears(I,T), bid(I).
bidding(I,T,no) :- appears(I,T), \+ bid(I).
query(bidding(I,T,As)) :- appears(I,T).
query(bidding(I,t1,no)) :- item(I).
evidence(bid(I), true) :- appears(I, t1), I \= i2.
