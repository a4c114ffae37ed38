"""ProbLog's term classes (`problog.logic`) on tablog's terms."""

from __future__ import annotations

from typing import Any, List

from .. import _term
from .._term import And, AnnotatedDisjunction, Clause, Not, Or, Term, Var

__all__ = ["Term", "Constant", "Var", "Clause", "And", "Or", "Not", "AnnotatedDisjunction", "list2term", "term2list", "Object"]


class Constant(_term.Constant):
    """ProbLog's `Constant`: a number, or (for a `str`) the atom of that name, as
    `Constant("c1")` is `c1` in ProbLog's programs."""

    def __new__(cls, value: Any, *args: Any, **kwargs: Any):  # type: ignore[misc]
        if isinstance(value, str):
            return Term(value)
        return super().__new__(cls)

    def __init__(self, value: Any, *args: Any, **kwargs: Any) -> None:
        super().__init__(value)


Object = Constant


def list2term(items: List[Any]) -> Term:
    """The Prolog list of `items`."""
    out: Term = Term("[]")
    for item in reversed(items):
        out = Term(".", item, out)
    return out


def term2list(t: Term) -> List[Term]:
    """The elements of a proper Prolog list."""
    out = []
    while t.functor == "." and t.arity == 2:
        out.append(t.args[0])
        t = t.args[1]
    if not (t.functor == "[]" and t.arity == 0):
        raise ValueError("not a proper list")
    return out
