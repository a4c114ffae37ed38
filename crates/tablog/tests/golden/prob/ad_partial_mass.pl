0.2::c(red); 0.5::c(green).
none :- \+c(red), \+c(green).
query(none). query(c(green)).
