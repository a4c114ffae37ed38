% A shopping list whose items are each bought with some probability.
:- use_module(library(lists)).
0.8::buy(bread). 0.5::buy(milk). 0.3::buy(cheese).
price(bread, 2). price(milk, 1). price(cheese, 5).
basket(B) :- findall(I, buy(I), B).
cost(C) :- basket(B), findall(P, (member(I, B), price(I, P)), Ps), sum_list(Ps, C).
expensive :- cost(C), C > 4.
query(cost(_)).
query(expensive).
