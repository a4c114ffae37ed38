"""The exceptions tablog raises: one class per ProbLog error class, all under `TablogError`.

Each carries the diagnostic as the command line shows it (`rendered`: the message, the
source excerpt with the span underlined, the help), its stable `code`
(`tablog::parse::syntax`, ...), and `location`, `(file, line, column)` of the span or `None`.
`str(error)` is the rendered diagnostic, so an uncaught error in a notebook reads like the CLI's.
`tablog.TypeError`, `tablog.ArithmeticError` and `tablog.IOError` are also Python's own
`TypeError`, `ArithmeticError` and `OSError`.
"""

from __future__ import annotations

import builtins
from typing import Optional, Tuple

__all__ = [
    "TablogError",
    "ParseError",
    "UnknownClause",
    "NonGroundProbabilisticClause",
    "NegativeCycle",
    "InconsistentEvidenceError",
    "NonGroundQuery",
    "InvalidValue",
    "CallModeError",
    "IndirectCallCycleError",
    "GroundingError",
    "UnmatchedCharacter",
    "ArithmeticError",
    "TypeError",
    "GroundingLimit",
    "CompilationLimit",
    "UnsupportedFeature",
    "UserError",
    "IOError",
    "OccursCheck",
]


class TablogError(Exception):
    """An error of a tablog run, with ProbLog's class name (`class_name`)."""

    class_name = "TablogError"

    def __init__(
        self,
        message: str,
        code: str = "",
        rendered: Optional[str] = None,
        location: Optional[Tuple[str, int, int]] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.code = code
        self.rendered = rendered if rendered is not None else f"{self.class_name}: {message}"
        self.location = location

    def __str__(self) -> str:
        return self.rendered.rstrip("\n")


def _make(name: str, doc: str, *bases: type) -> type:
    return type(name, bases or (TablogError,), {"__doc__": doc, "class_name": name, "__module__": "tablog"})


ParseError = _make("ParseError", "The program text is not valid ProbLog.")
UnknownClause = _make("UnknownClause", "A called predicate has no clauses.")
NonGroundProbabilisticClause = _make("NonGroundProbabilisticClause", "A probabilistic fact or head was not ground when used.")
NegativeCycle = _make("NegativeCycle", "A cycle through negation, which ProbLog does not allow.")
InconsistentEvidenceError = _make("InconsistentEvidenceError", "The evidence has probability 0.")
NonGroundQuery = _make("NonGroundQuery", "A query or evidence atom stayed non-ground.")
InvalidValue = _make("InvalidValue", "A probability or value outside its range.")
CallModeError = _make("CallModeError", "A builtin was called with arguments of the wrong kind.")
IndirectCallCycleError = _make("IndirectCallCycleError", "A cycle through call/N or findall that cannot be grounded.")
GroundingError = _make("GroundingError", "Grounding failed.")
UnmatchedCharacter = _make("UnmatchedCharacter", "A quote or bracket is not closed.")
ArithmeticError = _make("ArithmeticError", "An arithmetic evaluation failed.", TablogError, builtins.ArithmeticError)
TypeError = _make("TypeError", "A value has the wrong type.", TablogError, builtins.TypeError)
GroundingLimit = _make("GroundingLimit", "Grounding ran out of its budget (time, memory, depth) or was interrupted.")
CompilationLimit = _make("CompilationLimit", "Compilation ran out of its budget or was interrupted.")
UnsupportedFeature = _make("UnsupportedFeature", "A ProbLog feature tablog does not support.")
UserError = _make("UserError", "The program raised an error (throw/1, error/1).")
IOError = _make("IOError", "A file could not be read.", TablogError, builtins.OSError)
OccursCheck = _make("OccursCheck", "A unification would create an infinite term.")

_BY_NAME = {cls.class_name: cls for cls in [globals()[n] for n in __all__]}


def error_class(name: str) -> type:
    """The exception class for a ProbLog error class name (`TablogError` if unknown)."""
    return _BY_NAME.get(name, TablogError)
