"""`problog.tasks.sample` on tablog: forward sampling given the evidence."""

from __future__ import annotations

from typing import Any, Dict, Iterator, Union

from ..._term import Term
from ..program import _model_of

__all__ = ["sample", "estimate"]


def sample(model: Any, n: int = 1, format: str = "str", propagate_evidence: bool = False, distributions: Any = None, progress: bool = False, seed: int = 0, **kwargs: Any) -> Iterator[Union[str, Dict[Term, bool]]]:
    """`n` sampled worlds: as ProbLog's text (`format="str"`: one `q.` line per true query)
    or as `{query: value}` dictionaries (`format="dict"`)."""
    if n <= 0:
        raise ValueError("tablog samples a given number of worlds: n must be at least 1")
    samples = _model_of(model).sample(n, seed=seed)
    for world in samples.worlds:
        if format == "str":
            yield "\n".join(f"{q}." for q, v in world.items() if v)
        else:
            yield dict(world)


def estimate(model: Any, n: int = 1000, seed: int = 0, **kwargs: Any) -> Dict[Term, float]:
    """The estimated probability of each query from `n` samples."""
    return dict(_model_of(model).sample(n, seed=seed).estimates())
