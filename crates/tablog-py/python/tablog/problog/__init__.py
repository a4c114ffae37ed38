"""ProbLog's Python API on tablog: change `from problog...` to `from tablog.problog...`.

Covered, to the extent the ProbLog documentation's scripts use them: `get_evaluatable()`
(`create_from(program).evaluate()` → `{Term: probability}`), `program.PrologString`,
`program.PrologFile`, `program.SimpleProgram`, `logic.Term` / `Constant` / `Var` /
`AnnotatedDisjunction` with the clause operators, `tasks.dtproblog.dtproblog`,
`tasks.sample.sample`, and `learning.lfi.run_lfi`. The knowledge compiler is always tablog's
own: the name given to `get_evaluatable(name)` is accepted and ignored.
"""

from __future__ import annotations

from typing import Any, Optional

from .program import LogicProgram, _model_of

__all__ = ["get_evaluatable", "Evaluatable"]


class Evaluatable:
    """A program ready to evaluate (what ProbLog's `create_from` returns)."""

    def __init__(self, model: Any, evidence: Optional[dict] = None) -> None:
        self._model = model
        self._evidence = dict(evidence or {})

    def evaluate(self, evidence: Optional[dict] = None, keep_evidence: bool = False, semiring: Any = None, **kwargs: Any) -> dict:
        """`{query term: probability}` given the program's evidence and `evidence`."""
        if semiring is not None and type(semiring).__name__ not in ("SemiringProbability", "SemiringLogProbability"):
            raise NotImplementedError(f"tablog evaluates probabilities only, not the semiring {type(semiring).__name__}")
        given = dict(self._evidence)
        given.update(evidence or {})
        if not given:
            return dict(self._model.probabilities())
        # As ProbLog: the given values override the program's evidence atoms; atoms the program
        # does not declare as evidence are ignored, and the program's other evidence is kept
        # only with keep_evidence.
        by_text = {str(k): v for k, v in given.items()}
        effective = []
        for atom, value in self._model.evidence().items():
            if str(atom) in by_text:
                if by_text[str(atom)] is not None:
                    effective.append((str(atom), bool(by_text[str(atom)])))
            elif keep_evidence:
                effective.append((str(atom), value))
        # ProbLog grounds with the program's evidence and only then sets the given values: the
        # answers are those of the program as written, and one that the new values rule out
        # (tablog's grounding drops it) has probability 0.
        declared = self._model.probabilities()
        values = self._model._probabilities(None, effective, True)
        return {k: values.get(k, 0.0) for k in declared}


class _Factory:
    def create_from(self, obj: Any, evidence: Optional[dict] = None, **kwargs: Any) -> Evaluatable:
        return Evaluatable(_model_of(obj), evidence)

    def __call__(self, *args: Any, **kwargs: Any) -> "_Factory":
        return self


def get_evaluatable(name: Optional[str] = None, semiring: Any = None) -> _Factory:
    """The evaluator factory (`get_evaluatable().create_from(program).evaluate()`)."""
    return _Factory()
