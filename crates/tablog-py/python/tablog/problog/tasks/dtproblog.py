"""`problog.tasks.dtproblog` on tablog."""

from __future__ import annotations

from typing import Any, Dict, Optional, Tuple

from ..._term import Term
from ..program import _model_of

__all__ = ["dtproblog"]


def dtproblog(model: Any, search: Optional[str] = None, koption: Any = None, locations: bool = False, web: bool = False, **kwargs: Any) -> Tuple[Dict[Term, int], float, Dict[str, Any]]:
    """The best strategy: `(decisions {decision: 0|1}, expected utility, statistics)`.

    `search` is `"exhaustive"` (the default; tablog's exact branch and bound) or `"local"`.
    """
    strategy = _model_of(model).decide("local" if search == "local" else "exact")
    decisions = {t: int(v) for t, v in strategy.choices.items()}
    return decisions, strategy.score, {"exact": strategy.exact}
