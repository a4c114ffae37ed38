:- initialization(main).
query(a).
