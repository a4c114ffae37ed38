0.5::a.
check :- a, error(bad_state).
query(check).
