% included by consult.pl
0.5::a.
0.4::b.
