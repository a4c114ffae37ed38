% differs from ProbLog 2.3: ProbLog loads Python extern modules; tablog runs no Python and says so
:- use_module('helpers.py').
a.
query(a).
