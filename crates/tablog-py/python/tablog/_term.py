"""Terms as Python values: `Term`, `Constant` and `Var`, shaped like ProbLog's.

A term is immutable and hashable; two terms are equal when their structure is, so
`Term("alarm")` is a key of the dictionary `probabilities()` returns. `str()` gives the term
in ProbLog's syntax, printed by the same code as the `tablog` command line.
"""

from __future__ import annotations

from typing import Any, Iterable, Optional, Tuple, Union

from . import _native

__all__ = ["Term", "Constant", "Var", "Clause", "And", "Or", "Not", "AnnotatedDisjunction", "term", "TermLike"]


class Term:
    """A Prolog term: an atom (`Term("alarm")`) or a compound (`Term("calls", Term("john"))`).

    `functor` is the name, `args` the arguments (a tuple of terms), `arity` their number.
    Arguments given as Python values are converted: an `int` or `float` becomes a
    `Constant`, a `str` an atom. As in ProbLog, `p=` annotates a term with a probability
    (`Term("heads", C, p=0.4)` is `0.4::heads(C)`; equality ignores it), and the operators
    build program statements: `head << body` a clause, `a & b` a conjunction, `a | b` a
    disjunction, `~a` the negation `\\+a` (see `tablog.problog.program.SimpleProgram`).
    """

    __slots__ = ("functor", "args", "probability", "_hash", "_text")

    def __init__(self, functor: str, *args: Any, p: Any = None) -> None:
        if not isinstance(functor, str):
            raise TypeError(f"a functor is a str, not {type(functor).__name__}")
        self.functor = functor
        self.args: Tuple["Term", ...] = tuple(term(a) for a in args)
        self.probability = None if p is None else term(p)
        self._hash = hash((self.functor, self.args))
        self._text = None

    @classmethod
    def from_string(cls, text: str) -> "Term":
        """The term written in `text` (`Term.from_string("edge(a, [1,2])")`)."""
        return from_native(_native.parse_term(text))

    def with_probability(self, p: Any = None) -> "Term":
        """The same term annotated with probability `p` (None: without)."""
        t = Term(self.functor, *self.args, p=p)
        return t

    @property
    def arity(self) -> int:
        return len(self.args)

    @property
    def signature(self) -> str:
        """`name/arity`, as in `alarm/0`."""
        return f"{self.functor}/{self.arity}"

    def with_args(self, *args: Any, p: Any = None) -> "Term":
        """The same functor with other arguments."""
        return Term(self.functor, *args, p=p)

    def __call__(self, *args: Any, p: Any = None) -> "Term":
        """`Term("edge")(1, 2)` is `edge(1,2)`, as in ProbLog."""
        return Term(self.functor, *args, p=p)

    def __invert__(self) -> "Term":
        """`~t` is the negation `\\+t`."""
        return Not(self)

    def __lshift__(self, body: "Term") -> "Clause":
        return Clause(self, body)

    def __and__(self, other: "Term") -> "Term":
        return And(self, other)

    def __or__(self, other: "Term") -> "Term":
        return Or(self, other)

    def is_ground(self) -> bool:
        return all(a.is_ground() for a in self.args)

    def _encode(self) -> Any:
        if not self.args:
            return self.functor
        return (self.functor, tuple(a._encode() for a in self.args))

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        return (
            isinstance(other, Term)
            and not isinstance(other, (Constant, Var))
            and self._hash == other._hash  # type: ignore[attr-defined]
            and self.functor == other.functor  # type: ignore[attr-defined]
            and self.args == other.args  # type: ignore[attr-defined]
        )

    def __hash__(self) -> int:
        return self._hash

    def __str__(self) -> str:
        if self._text is None:
            self._text = _native.term_text(self._encode())
        if self.probability is not None:
            return f"{self.probability}::{self._text}"
        return self._text

    def __repr__(self) -> str:
        return str(self)

    def __lt__(self, other: "Term") -> bool:
        return str(self) < str(other)


class Constant(Term):
    """A number (`Constant(3)`, `Constant(0.5)`) or a double-quoted string (`Constant("a b")`
    with `string=True`)."""

    __slots__ = ("value", "string")

    def __init__(self, value: Union[int, float, str], string: bool = False) -> None:
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise TypeError(f"a constant is an int, a float or a str, not {value!r}")
        if isinstance(value, str) and not string:
            raise TypeError("a str constant is a string: pass string=True, or use Term(name) for an atom")
        self.value = value
        self.probability = None
        self.string = isinstance(value, str)
        self.functor = value  # type: ignore[assignment]
        self.args = ()
        self._hash = hash(("$const", value))
        self._text = None

    def is_ground(self) -> bool:
        return True

    def _encode(self) -> Any:
        return ('"', self.value) if self.string else self.value

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Constant):
            return self.string == other.string and self.value == other.value and type(self.value) is type(other.value)
        if isinstance(other, (int, float)) and not isinstance(other, bool):
            return not self.string and self.value == other and type(self.value) is type(other)
        return False

    def __hash__(self) -> int:
        return self._hash

    def __int__(self) -> int:
        return int(self.value)  # type: ignore[arg-type]

    def __float__(self) -> float:
        return float(self.value)  # type: ignore[arg-type]


class Var(Term):
    """A variable (`Var("X")`), as in a non-ground answer."""

    __slots__ = ("name",)

    def __init__(self, name: str) -> None:
        self.name = name
        self.probability = None
        self.functor = name
        self.args = ()
        self._hash = hash(("$var", name))
        self._text = None

    def is_ground(self) -> bool:
        return False

    def _encode(self) -> Any:
        return ("$VAR", self.name)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Var) and other.name == self.name

    def __hash__(self) -> int:
        return self._hash


def _operand(t: Term, priority: int) -> str:
    """`t` as an operand of an operator of `priority` (parenthesised when it binds looser)."""
    text = str(t)
    loose = {"Clause": 1200, "Or": 1100, "And": 1000}.get(type(t).__name__, 0)
    return f"({text})" if loose >= priority and loose else text


class Clause(Term):
    """`head :- body` (`head << body`); the head may carry a probability."""

    __slots__ = ("head", "body")

    def __init__(self, head: Term, body: Term) -> None:
        Term.__init__(self, ":-", head, body)
        self.head, self.body = term(head), term(body)

    def __str__(self) -> str:
        return f"{self.head} :- {self.body}"


class And(Term):
    """The conjunction `a, b` (`a & b`)."""

    __slots__ = ("op1", "op2")

    def __init__(self, op1: Term, op2: Term) -> None:
        Term.__init__(self, ",", op1, op2)
        self.op1, self.op2 = self.args

    def __str__(self) -> str:
        return f"{_operand(self.op1, 1000)}, {str(self.op2) if isinstance(self.op2, And) else _operand(self.op2, 1000)}"


class Or(Term):
    """The disjunction `a; b` (`a | b`)."""

    __slots__ = ("op1", "op2")

    def __init__(self, op1: Term, op2: Term) -> None:
        Term.__init__(self, ";", op1, op2)
        self.op1, self.op2 = self.args

    def __str__(self) -> str:
        return f"{_operand(self.op1, 1100)}; {str(self.op2) if isinstance(self.op2, Or) else _operand(self.op2, 1100)}"


class Not(Term):
    """The negation `\\+a` (`~a`)."""

    __slots__ = ()

    def __init__(self, functor: Any, child: Any = None) -> None:
        # ProbLog writes Not('\\+', a); Not(a) is accepted too.
        if child is None:
            functor, child = "\\+", functor
        Term.__init__(self, "\\+", child)

    @property
    def child(self) -> Term:
        return self.args[0]

    def __str__(self) -> str:
        return f"\\+{_operand(self.child, 1)}" if isinstance(self.child, (And, Or, Clause)) else f"\\+{self.child}"


class AnnotatedDisjunction(Term):
    """`p1::h1; p2::h2 :- body` from heads that carry their probabilities."""

    __slots__ = ("heads", "body")

    def __init__(self, heads: Iterable[Term], body: Optional[Term] = None) -> None:
        self.heads = [term(h) for h in heads]
        self.body = None if body is None else term(body)
        Term.__init__(self, ":-", Term(";", *self.heads) if len(self.heads) > 1 else self.heads[0], body if body is not None else Term("true"))

    def __str__(self) -> str:
        text = "; ".join(str(h) for h in self.heads)
        return f"{text} :- {self.body}" if self.body is not None else text


TermLike = Union[Term, str, int, float]


def term(value: Any) -> Term:
    """A `Term` from a term or a plain Python value (`str` → atom, number → `Constant`)."""
    if isinstance(value, Term):
        return value
    if isinstance(value, bool):
        raise TypeError("a bool is not a term")
    if isinstance(value, (int, float)):
        return Constant(value)
    if isinstance(value, str):
        return Term(value)
    raise TypeError(f"cannot make a term of {value!r}")


def from_native(value: Any) -> Term:
    """A `Term` from the extension's encoding (see `crates/tablog-py/src/lib.rs`)."""
    if isinstance(value, str):
        return Term(value)
    if isinstance(value, tuple):
        head, tail = value
        if isinstance(tail, tuple):
            t = Term.__new__(Term)
            t.functor = head
            t.args = tuple(from_native(a) for a in tail)
            t.probability = None
            t._hash = hash((head, t.args))
            t._text = None
            return t
        if head == "$VAR":
            return Var(tail)
        return Constant(tail, string=True)
    return Constant(value)


def natives(values: Iterable[Any]) -> list:
    return [from_native(v) for v in values]
