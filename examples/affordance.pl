% The paper's affordance fragment: the effect of an action on a main object, as an annotated
% disjunction over displacement-magnitude clusters conditioned on the hand motion and the
% initial relative distance to the secondary object (Moldovan et al., Sec. IV).
%
% Shows: annotated disjunctions with bodies, the paper's `<-` notation, evidence on an observed
% effect, and action recognition as the posterior of the unobserved hand motion.
%
%   tablog examples/affordance.pl

obj(o1). obj(o2).
shape(o1, cube). shape(o2, cyl).
initRelDist(o1, o2, 4).

% The robot did one of its three actions, uniformly a priori.
1/3::handMotion(o1, o2, tap); 1/3::handMotion(o1, o2, push); 1/3::handMotion(o1, o2, grasp).

% dispMag clusters: 1 (< 1 cm), 2 (1-3 cm), 3 (3-5 cm), 4 (> 5 cm).
0.03::dispMag(ObjM,1); 0.22::dispMag(ObjM,2); 0.25::dispMag(ObjM,3); 0.5::dispMag(ObjM,4)
    <- handMotion(ObjM,ObjS,push), initRelDist(ObjM,ObjS,4).
0.10::dispMag(ObjM,1); 0.45::dispMag(ObjM,2); 0.35::dispMag(ObjM,3); 0.10::dispMag(ObjM,4)
    <- handMotion(ObjM,ObjS,tap), initRelDist(ObjM,ObjS,4).
0.05::dispMag(ObjM,1); 0.05::dispMag(ObjM,2); 0.30::dispMag(ObjM,3); 0.60::dispMag(ObjM,4)
    <- handMotion(ObjM,ObjS,grasp), initRelDist(ObjM,ObjS,4).

% A cylinder that is hit may roll on: contact makes the secondary object move.
0.6::moved(ObjS) :- handMotion(ObjM, ObjS, push), shape(ObjS, cyl).
0.2::moved(ObjS) :- handMotion(ObjM, ObjS, tap), shape(ObjS, cyl).

% Observed: the main object moved more than 5 cm, the secondary object did not move.
evidence(dispMag(o1, 4)).
evidence(moved(o2), false).

query(handMotion(o1, o2, A)).
