% task: lfi ad_mixed.ev -s 1
% Fixed and tunable heads in one disjunction: cold keeps 0.2, warm and hot share the 0.8 left
% in proportion to their expected counts (warm twice, hot once).
0.2::cold; t(_)::warm; t(_)::hot.
