% line comment
/* block
   comment */ 0.5::a. % trailing
/* another */ query(a).
