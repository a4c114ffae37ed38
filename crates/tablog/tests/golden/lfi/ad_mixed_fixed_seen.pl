% task: lfi ad_mixed_fixed_seen.ev -s 1
% An example that observes only the fixed head (c1) says nothing about the tunable one: its
% grounding holds no tunable choice, so it adds no count (c0 = 1/3, not 1/4).
t(_)::c0; 0.1::c1.
