"""ProbLog programs as Python objects: `PrologString`, `PrologFile`, `SimpleProgram`."""

from __future__ import annotations

import os
from typing import Any, Iterator, List, Union

from .. import _model
from .._term import Term

__all__ = ["LogicProgram", "PrologString", "PrologFile", "SimpleProgram"]


class LogicProgram:
    """A program tablog can load (its `text()`)."""

    def text(self) -> str:
        raise NotImplementedError

    def _model(self) -> "_model.Model":
        return _model.Model.from_string(self.text(), name=self._name())

    def _name(self) -> str:
        return "<program>"

    def __str__(self) -> str:
        return self.text()


class PrologString(LogicProgram):
    """A program given as text."""

    def __init__(self, string: str, parser: Any = None, factory: Any = None, source_root: str = ".", source_files: Any = None, identifier: int = 0) -> None:
        self.string = string
        self.source_root = source_root

    def text(self) -> str:
        return self.string

    def _name(self) -> str:
        return "<string>"


class PrologFile(LogicProgram):
    """A program read from a file (relative `consult/1` paths are resolved from it)."""

    def __init__(self, filename: Union[str, "os.PathLike[str]"], parser: Any = None, factory: Any = None, identifier: int = 0) -> None:
        self.filename = os.fspath(filename)

    def text(self) -> str:
        with open(self.filename, encoding="utf-8") as f:
            return f.read()

    def _model(self) -> "_model.Model":
        return _model.Model.load(self.filename)


class SimpleProgram(LogicProgram):
    """A program built statement by statement (`p += coin(Constant("c1"))`)."""

    def __init__(self) -> None:
        self._statements: List[Term] = []

    def add_clause(self, clause: Term, scope: Any = None) -> None:
        self._statements.append(clause)

    def add_fact(self, fact: Term, scope: Any = None) -> None:
        self._statements.append(fact)

    def add_statement(self, statement: Term) -> None:
        self._statements.append(statement)

    def __iadd__(self, statement: Term) -> "SimpleProgram":
        self._statements.append(statement)
        return self

    def __iter__(self) -> Iterator[Term]:
        return iter(self._statements)

    def __len__(self) -> int:
        return len(self._statements)

    def text(self) -> str:
        return "".join(f"{s}.\n" for s in self._statements)


def _model_of(obj: Any) -> "_model.Model":
    """The tablog model of a ProbLog program object, a `tablog.Model`, or program text."""
    if isinstance(obj, _model.Model):
        return obj
    if isinstance(obj, LogicProgram):
        return obj._model()
    if isinstance(obj, str):
        return _model.Model.from_string(obj)
    raise TypeError(f"not a program: {obj!r}")
