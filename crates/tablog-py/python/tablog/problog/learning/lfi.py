"""`problog.learning.lfi` on tablog: learning from interpretations."""

from __future__ import annotations

from typing import Any, Iterable, List, Optional, Sequence, Tuple

from ..._term import Term
from ..program import _model_of

__all__ = ["run_lfi", "LFIProblem"]


class LFIProblem:
    """What `run_lfi` learned (`get_model()` is the learned program)."""

    def __init__(self, learned: Any) -> None:
        self._learned = learned
        self.iteration = learned.iterations

    def get_model(self) -> str:
        return self._learned.program.strip("\n") + "\n"


def _ev_text(examples: Iterable[Sequence[Tuple[Any, Any]]]) -> str:
    chunks = []
    for example in examples:
        lines = []
        for atom, value in example:
            if value is None:
                continue
            lines.append(f"evidence({atom}, {'true' if value else 'false'}).")
        chunks.append("\n".join(lines))
    return "\n---\n".join(chunks) + "\n"


def run_lfi(program: Any, examples: Any, output_model: Optional[str] = None, max_iter: int = 10000, min_improv: float = 1e-10, seed: Optional[int] = None, normalize: bool = True, **kwargs: Any) -> Tuple[float, List[float], List[Term], int, LFIProblem]:
    """Learns the `t(_)` parameters: `(log likelihood, weights, names, iterations, problem)`.

    `examples` is a list of interpretations, each a list of `(Term, True/False/None)`.
    """
    text = examples if isinstance(examples, str) else _ev_text(examples)
    learned = _model_of(program).learn(text, max_iter, min_improvement=min_improv, seed=seed or 0, normalize=normalize)
    if output_model is not None:
        with open(output_model, "w", encoding="utf-8") as f:
            f.write(learned.program)
    names = [Term.from_string(name) for name in learned.parameters]
    weights = list(learned.parameters.values())
    return learned.log_likelihood, weights, names, learned.iterations, LFIProblem(learned)
