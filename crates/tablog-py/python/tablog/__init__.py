"""tablog: exact ProbLog and DTProbLog inference, fast, from Python.

>>> import tablog
>>> m = tablog.Model.from_string('''
... 0.1::burglary. 0.2::earthquake.
... 0.9::alarm :- burglary.  0.8::alarm :- earthquake.
... query(alarm).
... ''')
>>> round(m.probabilities()["alarm"], 4)
0.2356

`Model` holds a program; `Term`, `Constant` and `Var` are its terms; every error is a
`TablogError` subclass named after ProbLog's error class (`ParseError`, ...). ProbLog scripts
run on tablog through `tablog.problog` (`from tablog.problog.program import PrologString`).
"""

from . import _errors
from ._errors import *  # noqa: F401,F403  (the ProbLog error classes)
from ._errors import TablogError, error_class
from . import _model
from ._model import *  # noqa: F401,F403  (Model and the result classes)
from ._native import __version__
from ._term import Constant, Term, Var, term

__all__ = (
    ["Term", "Constant", "Var", "term", "TablogError", "error_class", "__version__"]
    + _model.__all__
    + [name for name in _errors.__all__ if name != "TablogError"]
)
