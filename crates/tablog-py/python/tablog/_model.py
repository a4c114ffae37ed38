"""`tablog.Model`: a loaded ProbLog program and every inference task on it."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

from . import _native
from ._term import Term, TermLike, from_native

__all__ = [
    "Model",
    "Probabilities",
    "Strategy",
    "Bounds",
    "Estimate",
    "Assignment",
    "MostProbableExplanation",
    "Samples",
    "Explanation",
    "Proof",
    "Learned",
    "Scene",
    "SceneObject",
    "Relation",
    "Step",
    "Displacement",
]

Evidence = Union[Mapping[TermLike, bool], Iterable[Tuple[TermLike, bool]], None]
Queries = Union[TermLike, Iterable[TermLike], None]


class Probabilities(dict):
    """`{Term: probability}`; also indexable by the term's text (`p["calls(john)"]`)."""

    def _by_text(self, key: str) -> Optional[Term]:
        for k in self:
            if str(k) == key:
                return k
        return None

    def __missing__(self, key: Any) -> float:
        if isinstance(key, str):
            found = self._by_text(key)
            if found is not None:
                return dict.__getitem__(self, found)
        raise KeyError(key)

    def __contains__(self, key: object) -> bool:
        if isinstance(key, str):
            return self._by_text(key) is not None
        return dict.__contains__(self, key)

    def get(self, key: Any, default: Any = None) -> Any:
        try:
            return self[key]
        except KeyError:
            return default


@dataclass(frozen=True)
class Strategy:
    """A DTProbLog strategy: each ground decision's value and the expected utility."""

    choices: Dict[Term, bool]
    score: float
    #: False for the local search's answer (a local optimum), and when the time budget cut
    #: the exact search.
    exact: bool = True
    #: When the time budget cut the exact search: the optimum is at most this.
    upper_bound: Optional[float] = None

    def __iter__(self):
        # `choices, score = m.decide()` as with ProbLog's dtproblog().
        return iter((self.choices, self.score))


@dataclass(frozen=True)
class Estimate:
    """A sampled estimate of a probability: the value, its standard error and its 95%
    interval."""

    probability: float
    std_error: float
    interval: Tuple[float, float]


class Bounds(Probabilities):
    """`{Term: (lower, upper)}` for every query, also indexable by the term's text; `exact`
    when the compilation finished (the bounds are then equal), else `note` says which budget
    stopped it and how far the search got."""

    def __init__(self, exact: bool = True, note: str = ""):
        super().__init__()
        self.exact = exact
        self.note = note


@dataclass(frozen=True)
class Assignment:
    """A MAP assignment of the query atoms and its score (`problog map`)."""

    choices: Dict[Term, bool]
    score: float

    def __iter__(self):
        return iter((self.choices, self.score))


@dataclass(frozen=True)
class MostProbableExplanation:
    """The most probable world given the evidence: the queries' and the facts' values."""

    queries: Dict[Term, bool]
    choices: Dict[Term, bool]
    log_probability: float

    @property
    def probability(self) -> float:
        return math.exp(self.log_probability)


@dataclass(frozen=True)
class Samples:
    """Worlds drawn given the evidence (by rejection): each a `{query: value}` dictionary."""

    queries: List[Term]
    worlds: List[Dict[Term, bool]]
    probabilities: List[float]
    accepted: int
    rejected: int

    def __len__(self) -> int:
        return len(self.worlds)

    def __iter__(self):
        return iter(self.worlds)

    def __getitem__(self, i: int) -> Dict[Term, bool]:
        return self.worlds[i]

    def estimates(self) -> Probabilities:
        """The fraction of worlds in which each query holds."""
        n = len(self.worlds)
        out = Probabilities()
        for q in self.queries:
            out[q] = sum(1 for w in self.worlds if w[q]) / n if n else float("nan")
        return out


@dataclass(frozen=True)
class Proof:
    """One proof: the facts it chooses (`{fact: value}`), its probability, and what it adds
    to the proofs before it."""

    literals: Dict[Term, bool]
    probability: float
    added: float


@dataclass(frozen=True)
class Explanation:
    """The proofs of one query (`tablog explain`)."""

    query: Term
    #: None: the query has no derivation at all.
    proofs: Optional[List[Proof]]
    certain: bool
    probability: float
    #: P(query | evidence), when there is evidence.
    conditional: Optional[float] = None


@dataclass(frozen=True)
class Learned:
    """The result of `Model.learn`: the learned parameters and the learned model."""

    model: "Model"
    parameters: Dict[str, float]
    log_likelihood: float
    iterations: int
    #: The learned program text (what `tablog lfi -O` writes).
    program: str
    #: Numbers (from 1) of the examples skipped because their evidence is impossible.
    skipped: List[int] = field(default_factory=list)


@dataclass(frozen=True)
class SceneObject:
    """An object as perceived: its name, shape and centre on the table (cm)."""

    name: str
    shape: str
    x: float
    y: float


@dataclass(frozen=True)
class Relation:
    """How two objects stand: `rel_dist` cluster, `rel_ori` sector (and its name), contact."""

    a: str
    b: str
    rel_dist: int
    rel_ori: int
    sector: str
    touching: bool


@dataclass(frozen=True)
class Displacement:
    """How far an object moved in a step: `mag` cluster, `ori` sector (None when it did not
    move), and the planar displacement in cm."""

    mag: int
    ori: Optional[int]
    dx: float
    dy: float


@dataclass(frozen=True)
class Step:
    """One executed action and its effects."""

    action: str
    displacements: Dict[str, Displacement]
    contacts: List[Tuple[str, str]]
    toppled: List[str]


def _step(d: dict) -> Step:
    return Step(
        d["action"],
        {name: Displacement(mag, ori, dx, dy) for name, mag, ori, dx, dy in d["displacements"]},
        [tuple(c) for c in d["contacts"]],
        list(d["toppled"]),
    )


class Scene:
    """The tabletop as perceived after some step, with every step so far; a notebook shows
    it as a picture (`_repr_svg_`: the scene and one frame per step)."""

    def __init__(self, state: dict, svg: str) -> None:
        self.objects = [SceneObject(*o) for o in state["objects"]]
        self.relations = [Relation(*r) for r in state["relations"]]
        self.steps = [_step(s) for s in state["steps"]]
        self.svg = svg

    def _repr_svg_(self) -> str:
        return self.svg

    def object(self, name: str) -> SceneObject:
        for o in self.objects:
            if o.name == name:
                return o
        raise KeyError(name)

    def __repr__(self) -> str:
        objs = ", ".join(f"{o.name} {o.shape} ({o.x:.1f}, {o.y:.1f})" for o in self.objects)
        return f"<tablog.Scene: {objs}; {len(self.steps)} steps>"


def _query_texts(queries: Queries) -> Optional[List[str]]:
    if queries is None:
        return None
    if isinstance(queries, (str, Term)):
        queries = [queries]
    return [str(q) for q in queries]


def _evidence_pairs(evidence: Evidence) -> List[Tuple[str, bool]]:
    if evidence is None:
        return []
    items = evidence.items() if isinstance(evidence, Mapping) else evidence
    pairs = []
    for atom, value in items:
        if not isinstance(value, bool):
            raise TypeError(f"the evidence value of {atom} must be True or False, not {value!r}")
        pairs.append((str(atom), value))
    return pairs


def _literals(pairs: Sequence[Tuple[Any, bool]]) -> Dict[Term, bool]:
    return {from_native(t): v for t, v in pairs}


def _examples_text(examples: Any) -> Tuple[str, bool]:
    """`.ev` text from examples given as text, a list of dictionaries or a DataFrame."""
    if isinstance(examples, str):
        return examples, False
    if hasattr(examples, "to_dict") and hasattr(examples, "columns"):
        examples = examples.to_dict("records")
    chunks = []
    for example in examples:
        if isinstance(example, str):
            chunks.append(example)
            continue
        lines = []
        for atom, value in example.items():
            if value is None or (isinstance(value, float) and math.isnan(value)):
                continue
            if not isinstance(value, bool):
                if value in (0, 1):
                    value = bool(value)
                else:
                    raise TypeError(f"the value of {atom} must be True, False or missing, not {value!r}")
            lines.append(f"evidence({atom}, {'true' if value else 'false'}).")
        chunks.append("\n".join(lines))
    return "\n---\n".join(chunks) + "\n", False


class Model:
    """A ProbLog program, loaded once, with every inference task on it.

    >>> m = Model.from_string("0.3::rain. wet :- rain. query(wet).")
    >>> m.probabilities()
    {wet: 0.3}

    Each run has a time budget (`timeout`, seconds, for grounding and compiling together)
    and a memory budget (`max_memory`, MiB); Ctrl-C stops a run and raises
    `KeyboardInterrupt`. `probabilities()` keeps the circuits of its last few calls: the same
    call again, with no clause added since, only re-evaluates.
    """

    def __init__(self, *, timeout: float = 300.0, max_memory: Optional[int] = None) -> None:
        self._native = _native.Model(timeout, max_memory)

    @classmethod
    def from_string(
        cls,
        text: str,
        *,
        name: str = "<string>",
        timeout: float = 300.0,
        max_memory: Optional[int] = None,
    ) -> "Model":
        """A model from program text (`name` is what diagnostics call it)."""
        m = cls(timeout=timeout, max_memory=max_memory)
        m._native.add_source(text, name, os.getcwd())
        return m

    @classmethod
    def load(
        cls, path: Union[str, "os.PathLike[str]"], *, timeout: float = 300.0, max_memory: Optional[int] = None
    ) -> "Model":
        """A model from a `.pl` file (its `consult/1` and `csv_load/2` paths are relative to it)."""
        m = cls(timeout=timeout, max_memory=max_memory)
        m._native.add_file(os.fspath(path))
        return m

    @property
    def timeout(self) -> float:
        """Seconds for grounding and compiling together, per run."""
        return self._native.timeout

    @timeout.setter
    def timeout(self, seconds: float) -> None:
        self._native.timeout = seconds

    def add_clause(self, text: str) -> None:
        """Adds clauses (`"0.3::edge(a,b)."`, several at once if you like), as typed at the
        REPL: on an error nothing is added. Kept circuits are dropped."""
        self._native.add_source(text, "<add_clause>", os.getcwd())

    def forget(self) -> None:
        """Drops the circuits kept for repeated `probabilities()` calls (frees their memory)."""
        self._native.forget()

    def predicates(self) -> List[str]:
        """The predicates the program defines, as `name/arity`."""
        return self._native.predicates()

    def probabilities(self, queries: Queries = None, evidence: Evidence = None) -> Probabilities:
        """`{Term: P(query | evidence)}` for the program's queries, or for `queries` (terms or
        their text; non-ground ones give every answer) instead; `evidence` maps atoms to
        True/False and adds to the program's own."""
        return self._probabilities(_query_texts(queries), _evidence_pairs(evidence), False)

    def _probabilities(self, queries: Optional[List[str]], evidence: List[Tuple[str, bool]], replace: bool) -> Probabilities:
        pairs = self._native.probabilities(queries, evidence, replace)
        out = Probabilities()
        for t, p in pairs:
            out[from_native(t)] = p
        return out

    def evidence(self) -> Dict[Term, bool]:
        """The program's own ground evidence (`evidence/1,2` facts and rules), grounded."""
        return _literals(self._native.evidence())

    def decide(self, search: str = "exact", evidence: Evidence = None) -> Strategy:
        """DTProbLog: the strategy of maximum expected utility (`search="local"`: ProbLog's
        greedy local search)."""
        choices, score, exact, upper = self._native.decide(search, _evidence_pairs(evidence))
        return Strategy(_literals(choices), score, exact, upper)

    def bounds(
        self, queries: Queries = None, evidence: Evidence = None, gap: float = 1e-3, exact_share: float = 0.5
    ) -> Bounds:
        """A lower and an upper bound of every query given the evidence (`tablog prob
        --bounds`): exact if the compilation finishes in `exact_share` of the time budget,
        else anytime bounds found in the rest of it, narrowed until every interval is at most
        `gap` wide."""
        rows, exact, note = self._native.bounds(_query_texts(queries), _evidence_pairs(evidence), gap, exact_share)
        out = Bounds(exact=exact, note=note)
        for t, lo, hi in rows:
            out[from_native(t)] = (lo, hi)
        return out

    def estimate(
        self,
        n: int = 1000,
        seed: int = 0,
        queries: Queries = None,
        evidence: Evidence = None,
        method: str = "rejection",
        burn_in: int = 1000,
    ) -> Dict[Term, Estimate]:
        """Each query's probability estimated from `n` samples (`tablog sample --estimate`),
        with its standard error and 95% interval; `method` is "rejection", "likelihood"
        (likelihood weighting) or "mh" (Metropolis-Hastings, for rare evidence)."""
        rows = self._native.estimate(n, seed, _query_texts(queries), _evidence_pairs(evidence), method, burn_in)
        return {from_native(t): Estimate(p, se, (lo, hi)) for t, p, se, lo, hi in rows}

    def map(self, evidence: Evidence = None, marginal: bool = False) -> Assignment:
        """MAP: the most probable assignment of the query atoms given the evidence."""
        choices, score = self._native.map(marginal, _evidence_pairs(evidence))
        return Assignment(_literals(choices), score)

    def mpe(self, evidence: Evidence = None) -> MostProbableExplanation:
        """MPE: the most probable world given the evidence."""
        queries, choices, log_p = self._native.mpe(_evidence_pairs(evidence))
        return MostProbableExplanation(_literals(queries), _literals(choices), log_p)

    def sample(
        self,
        n: int = 100,
        seed: int = 0,
        queries: Queries = None,
        evidence: Evidence = None,
        method: str = "rejection",
        burn_in: int = 1000,
    ) -> Samples:
        """`n` worlds drawn given the evidence (reproducible for a `seed`): by rejection, or
        as a Metropolis-Hastings chain (`method="mh"`, after `burn_in` samples)."""
        terms, worlds, accepted, rejected = self._native.sample(
            n, seed, _query_texts(queries), _evidence_pairs(evidence), method, burn_in
        )
        qs = [from_native(t) for t in terms]
        return Samples(
            qs,
            [dict(zip(qs, values)) for values, _ in worlds],
            [p for _, p in worlds],
            accepted,
            rejected,
        )

    def explain(self, queries: Queries = None, evidence: Evidence = None) -> List[Explanation]:
        """The proofs of each query with their probabilities (`tablog explain`)."""
        out = []
        for t, proofs, certain, p, conditional in self._native.explain(
            _query_texts(queries), _evidence_pairs(evidence)
        ):
            listed = None if proofs is None else [Proof(_literals(l), q, a) for l, q, a in proofs]
            out.append(Explanation(from_native(t), listed, certain, p, conditional))
        return out

    def learn(
        self,
        examples: Any,
        iterations: int = 10_000,
        *,
        min_improvement: float = 1e-10,
        seed: int = 0,
        normalize: bool = True,
    ) -> Learned:
        """Learns the `t(_)` parameters from interpretations (`problog lfi`).

        `examples` is `.ev` text (interpretations of `evidence/2` facts separated by `---`),
        a list of `{atom: True/False}` dictionaries (a missing or None value is unobserved),
        or a pandas DataFrame with one column per atom. The learned model is a new `Model`.
        """
        text, csv = _examples_text(examples)
        params, ll, its, program, skipped = self._native.learn(
            text, csv, iterations, min_improvement, seed, normalize
        )
        learned = Model.from_string(program, name="<learned>", timeout=self.timeout)
        return Learned(learned, dict(params), ll, its, program, list(skipped))

    # The tabletop (programs that describe a scene with library(tabletop)).

    def act(self, action: str) -> Step:
        """Executes a tabletop action (`"push(o1)"`, `"tap(o2)"`, `"grasp(o1)"`,
        `"insert(o3, cube)"`) after the earlier ones; later queries see the world after it,
        as after the REPL's `:do`."""
        return _step(self._native.act(action))

    def undo(self) -> Optional[str]:
        """Takes back the last action; returns it (None when there was none)."""
        return self._native.undo()

    @property
    def actions(self) -> List[str]:
        """The actions executed so far."""
        return self._native.actions

    def scene(self, step: Optional[int] = None) -> Scene:
        """The perceived scene after `step` actions (default: all of them)."""
        return Scene(self._native.scene(step), self._native.scene_svg(False))

    def __repr__(self) -> str:
        preds = self.predicates()
        shown = ", ".join(preds[:6]) + (", ..." if len(preds) > 6 else "")
        return f"<tablog.Model: {len(preds)} predicates ({shown})>"
