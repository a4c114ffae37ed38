% task: lfi someheads.ev
% ProbLog's LFI tutorial shape: two coins, only "some heads" observed sometimes.
t(0.5)::heads1.
t(0.5)::heads2.
someHeads :- heads1.
someHeads :- heads2.
