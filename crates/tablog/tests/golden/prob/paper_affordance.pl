% the paper's dispMag AD conditioned on handMotion and initRelDist
0.4::handMotion(o1,o2,push); 0.6::handMotion(o1,o2,tap).
initRelDist(o1,o2,4).
0.03::dispMag(ObjM,1); 0.22::dispMag(ObjM,2); 0.25::dispMag(ObjM,3); 0.5::dispMag(ObjM,4) <- handMotion(ObjM,ObjS,push), initRelDist(ObjM,ObjS,4).
0.4::dispMag(ObjM,1); 0.4::dispMag(ObjM,2); 0.2::dispMag(ObjM,3) <- handMotion(ObjM,ObjS,tap), initRelDist(ObjM,ObjS,4).
evidence(dispMag(o1,4)).
query(handMotion(o1,o2,push)). query(dispMag(o1,1)).
