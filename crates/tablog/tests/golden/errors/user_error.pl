p :- error(my_error, 1).
query(p).
