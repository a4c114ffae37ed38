% The relational affordance model (Moldovan et al., Sec. IV, Fig. 3) as a ProbLog program with
% learnable parameters: a main object, acted on by the robot's hand, and a secondary object.
% Object properties O (before the action): shape, initRelDist (clusters split at 6, 10, 14 cm),
% initRelOri (8 sectors of 45 degrees, 1 = right, 3 = away, 5 = left, 7 = near), touching.
% Effects E (after it): dispMag (clusters split at 1, 3, 5 cm), dispOri (8 sectors; only for an
% object that moved, dispMag > 1) and contact between the two objects during the action.
% `tablog experiment placement` learns every t(_) from the robot's exploration with `tablog lfi`.
% A conditional distribution is one annotated disjunction keyed by its parents: the head
% `dispMagGiven(M, K, A, Sh, D)` carries the parent values A, Sh, D, so `t(_, A, Sh, D)` learns
% one distribution per combination, and `dispMag(M, K)` is read off the matching one.

pair(main, sec).
object(O) :- pair(O, _).
object(O) :- pair(_, O).

% The action, uniform a priori (the recogniser takes argmax_A P(A | O, E)). Logical constraint
% of the paper: the robot never grasps an object that touches another one.
1/3::handMotion(M,S,tap); 1/3::handMotion(M,S,push); 1/3::handMotion(M,S,grasp) :- pair(M,S), \+ touching(M,S).
1/2::handMotion(M,S,tap); 1/2::handMotion(M,S,push) :- pair(M,S), touching(M,S).

% Object properties, observed in every example.
t(_)::shape(O,cube); t(_)::shape(O,cylinder) :- object(O).
t(_)::initRelDist(M,S,1); t(_)::initRelDist(M,S,2); t(_)::initRelDist(M,S,3); t(_)::initRelDist(M,S,4) :- pair(M,S).
t(_)::initRelOri(M,S,1); t(_)::initRelOri(M,S,2); t(_)::initRelOri(M,S,3); t(_)::initRelOri(M,S,4);
  t(_)::initRelOri(M,S,5); t(_)::initRelOri(M,S,6); t(_)::initRelOri(M,S,7); t(_)::initRelOri(M,S,8) :- pair(M,S).
t(_,D)::touchingGiven(M,S,D) :- pair(M,S), initRelDist(M,S,D).
touching(M,S) :- touchingGiven(M,S,_).

moved(O) :- dispMag(O,K), K > 1.

% Effects on the main object: how far it moves depends on the action, its shape and how close
% the secondary object stands; where it goes depends on the action.
t(_,A,Sh,D)::dispMagGiven(M,1,A,Sh,D); t(_,A,Sh,D)::dispMagGiven(M,2,A,Sh,D);
  t(_,A,Sh,D)::dispMagGiven(M,3,A,Sh,D); t(_,A,Sh,D)::dispMagGiven(M,4,A,Sh,D) :-
  handMotion(M,S,A), shape(M,Sh), initRelDist(M,S,D).
dispMag(M,K) :- pair(M,_), dispMagGiven(M,K,_,_,_).
t(_,A)::dispOriGiven(M,1,A); t(_,A)::dispOriGiven(M,2,A); t(_,A)::dispOriGiven(M,3,A); t(_,A)::dispOriGiven(M,4,A);
  t(_,A)::dispOriGiven(M,5,A); t(_,A)::dispOriGiven(M,6,A); t(_,A)::dispOriGiven(M,7,A); t(_,A)::dispOriGiven(M,8,A) :-
  handMotion(M,_,A), moved(M).
dispOri(M,K) :- pair(M,_), dispOriGiven(M,K,_).

% Effects on the secondary object: it moves when the hand or the main object hits it, which
% depends on the action and on where it stands.
t(_,A,D,R)::dispMagGiven(S,1,A,D,R); t(_,A,D,R)::dispMagGiven(S,2,A,D,R);
  t(_,A,D,R)::dispMagGiven(S,3,A,D,R); t(_,A,D,R)::dispMagGiven(S,4,A,D,R) :-
  handMotion(M,S,A), initRelDist(M,S,D), initRelOri(M,S,R).
dispMag(S,K) :- pair(_,S), dispMagGiven(S,K,_,_,_).
t(_,A)::dispOriGiven(S,1,A); t(_,A)::dispOriGiven(S,2,A); t(_,A)::dispOriGiven(S,3,A); t(_,A)::dispOriGiven(S,4,A);
  t(_,A)::dispOriGiven(S,5,A); t(_,A)::dispOriGiven(S,6,A); t(_,A)::dispOriGiven(S,7,A); t(_,A)::dispOriGiven(S,8,A) :-
  handMotion(_,S,A), moved(S).
dispOri(S,K) :- pair(_,S), dispOriGiven(S,K,_).

% Contact between the two objects during the action.
t(_,A,D,R)::contactGiven(M,S,A,D,R) :- handMotion(M,S,A), initRelDist(M,S,D), initRelOri(M,S,R).
contact(M,S) :- contactGiven(M,S,_,_,_).
