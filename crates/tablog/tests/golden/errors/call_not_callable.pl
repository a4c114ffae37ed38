p :- call(1). query(p).
