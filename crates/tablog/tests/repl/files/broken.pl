% A file that does not parse, for tests/repl/toplevel.in.
broken(.
