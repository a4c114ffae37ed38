% A block comment that is never closed: the error points at where it opens.
a.
/* this comment runs to the end of the file
query(a).
