% AD instances per body variable: each student's grade is drawn independently.
student(s1). student(s2). course(c1). course(c2).
0.4::grade(S, C, high); 0.6::grade(S, C, low) :- student(S), course(C).
honours(S) :- student(S), grade(S, c1, high), grade(S, c2, high).
any_honours :- honours(_).
query(honours(_)).
query(any_honours).
