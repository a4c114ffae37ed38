0.8::alarm.
0.3::\+alarm :- broken.
0.4::broken.
query(alarm).
query(broken).
