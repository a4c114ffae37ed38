0.2::c(red); 0.5::c(green); 0.3::c(blue).
query(c(red)). query(c(green)). query(c(blue)).
