"""The Pythonic API: `tablog.Model`, its tasks, terms and errors."""

import math
import os
import signal
import threading
import time

import pytest

import tablog
from tablog import Constant, Model, Term, Var
from conftest import slow_to_compile

ALARM = """
0.1::burglary. 0.2::earthquake.
0.9::alarm :- burglary.
0.8::alarm :- earthquake.
0.7::calls(john) :- alarm.
0.6::calls(mary) :- alarm.
query(alarm). query(burglary).
"""


def test_probabilities_of_the_program_queries():
    m = Model.from_string(ALARM)
    p = m.probabilities()
    assert set(map(str, p)) == {"alarm", "burglary"}
    assert p[Term("alarm")] == pytest.approx(1 - 0.91 * 0.84, abs=1e-12)
    assert p["burglary"] == pytest.approx(0.1, abs=1e-12)


def test_queries_and_evidence_as_arguments():
    m = Model.from_string(ALARM)
    p = m.probabilities(queries=["burglary"], evidence={"calls(john)": True})
    assert list(map(str, p)) == ["burglary"]
    # P(b | j) by Bayes: P(j | b) P(b) / P(j).
    pa = 1 - 0.91 * 0.84
    pa_b = 1 - 0.1 * (1 - 0.8 * 0.2) / 1  # alarm given burglary: 1 - (1-.9)(1-.16)
    pa_b = 1 - 0.1 * 0.84
    expected = 0.7 * pa_b * 0.1 / (0.7 * pa)
    assert p["burglary"] == pytest.approx(expected, abs=1e-12)
    # Terms work as keys and as queries; a non-ground query gives every answer.
    p = m.probabilities(queries=[Term("calls", Var("X"))])
    assert {str(k) for k in p} == {"calls(john)", "calls(mary)"}
    # The program itself did not change.
    assert set(map(str, m.probabilities())) == {"alarm", "burglary"}


def test_repeated_calls_reuse_the_circuit_and_see_added_clauses():
    m = Model.from_string(ALARM)
    first = m.probabilities()
    for _ in range(50):
        assert m.probabilities() == first
    m.add_clause("0.5::alarm :- power_surge. 0.01::power_surge.")
    after = m.probabilities()
    assert after["alarm"] > first["alarm"]


def test_add_clause_is_all_or_nothing():
    m = Model.from_string(ALARM)
    before = m.probabilities()
    with pytest.raises(tablog.ParseError) as e:
        m.add_clause("0.5::alarm :- power_surge.\nbroken :- .")
    assert e.value.location == ("<add_clause>", 2, 11)
    assert m.probabilities() == before


def test_decide_map_mpe():
    m = Model.from_string(
        """
        ?::umbrella.
        0.3::rain.
        wet :- rain, \\+umbrella.
        utility(wet, -10). utility(umbrella, -2).
        """
    )
    s = m.decide()
    assert s.choices == {Term("umbrella"): True} and s.score == pytest.approx(-2.0)
    assert s.exact
    choices, score = m.decide(search="local")
    assert score == pytest.approx(-2.0)

    m = Model.from_string(ALARM.replace("query(alarm).", "query(earthquake).") + "evidence(alarm, true).")
    a = m.map()
    # P(e, not b, alarm) = 0.2 * 0.9 * 0.8 beats P(b, not e, alarm) = 0.1 * 0.8 * 0.9.
    assert a.choices == {Term("earthquake"): True, Term("burglary"): False}
    m = Model.from_string(ALARM + "evidence(calls(john), true).")
    e = m.mpe()
    assert e.queries[Term("alarm")] is True
    assert 0 < e.probability < 1 and math.isclose(math.log(e.probability), e.log_probability)


def test_sample_is_reproducible_and_estimates():
    m = Model.from_string("0.3::a. 0.6::b. c :- a, b. query(a). query(c).")
    s1, s2 = m.sample(n=400, seed=7), m.sample(n=400, seed=7)
    assert s1.worlds == s2.worlds and len(s1) == 400
    assert all(w[Term("c")] <= w[Term("a")] for w in s1)
    est = s1.estimates()
    assert abs(est["a"] - 0.3) < 0.1 and abs(est["c"] - 0.18) < 0.1


def test_explain():
    m = Model.from_string("0.5::a. 0.4::b. q :- a. q :- b. query(q).")
    (x,) = m.explain()
    assert str(x.query) == "q" and x.probability == pytest.approx(0.7)
    assert [p.probability for p in x.proofs] == pytest.approx([0.5, 0.4])
    assert sum(p.added for p in x.proofs) == pytest.approx(0.7)


def test_learn_from_dicts_text_and_frames():
    model = "t(0.5)::heads1. t(0.5)::heads2. twoheads :- heads1, heads2."
    examples = [{"heads1": True, "heads2": True}, {"heads1": False, "heads2": True}, {"heads1": True, "heads2": None}]
    learned = Model.from_string(model).learn(examples)
    assert learned.parameters["t(0.5)::heads1"] == pytest.approx(2 / 3, abs=1e-6)
    assert learned.parameters["t(0.5)::heads2"] == pytest.approx(1.0, abs=1e-6)
    p = learned.model.probabilities(queries=["twoheads"])
    assert p["twoheads"] == pytest.approx(2 / 3, abs=1e-6)
    text = "evidence(heads1, true).\nevidence(heads2, false).\n---\nevidence(heads1, false).\n"
    learned = Model.from_string(model).learn(text)
    assert learned.parameters["t(0.5)::heads1"] == pytest.approx(0.5, abs=1e-6)


class _Frame:
    """What `learn` uses of a pandas DataFrame (CI installs no pandas): `columns` and
    `to_dict("records")`, with NaN for a missing value as pandas gives it."""

    def __init__(self, columns):
        self.columns = list(columns)
        self._rows = [dict(zip(columns, values)) for values in zip(*columns.values())]

    def to_dict(self, orient):
        assert orient == "records"
        return self._rows


def test_learn_from_a_data_frame():
    model = "t(0.5)::heads1. t(0.5)::heads2. twoheads :- heads1, heads2."
    frame = _Frame({"heads1": [True, False, True], "heads2": [1, 1, float("nan")]})
    learned = Model.from_string(model).learn(frame)
    assert learned.parameters["t(0.5)::heads1"] == pytest.approx(2 / 3, abs=1e-6)
    assert learned.parameters["t(0.5)::heads2"] == pytest.approx(1.0, abs=1e-6)


def test_terms():
    t = Term("f", 1, 2.5, Term("a b"), Var("X"), Constant("s t", string=True))
    assert str(t) == "f(1,2.5,'a b',X,\"s t\")"
    assert t.arity == 5 and t.functor == "f" and t.args[0] == Constant(1)
    assert Term("alarm") == Term("alarm") and hash(Term("alarm")) == hash(Term("alarm"))
    assert Term("a") != Term("b") and Term("a") != Constant(1)
    assert Term.from_string("edge(a, [1,2])") == Term("edge", Term("a"), Term(".", 1, Term(".", 2, Term("[]"))))
    assert str(Term.from_string("edge(a, [1,2])")) == "edge(a,[1, 2])"
    assert str(Term("heads", Var("C"), p=0.4)) == "0.4::heads(C)"
    assert str(Term("w") << (Term("a") & ~Term("b"))) == "w :- a, \\+b"
    assert {Term("x"): 1}[Term.from_string("x")] == 1


def test_errors_carry_problog_classes_and_spans():
    with pytest.raises(tablog.ParseError) as e:
        Model.from_string("a :- b\nc.", name="m.pl")
    err = e.value
    assert isinstance(err, tablog.TablogError) and err.class_name == "ParseError"
    assert err.location[0] == "m.pl" and err.code.startswith("tablog::parse")
    assert "m.pl:" in str(err) and "ParseError" in str(err)
    with pytest.raises(tablog.InconsistentEvidenceError):
        Model.from_string("0.5::a. evidence(a, true). evidence(a, false). query(a).").probabilities()
    with pytest.raises(tablog.UnknownClause):
        Model.from_string("q :- nope. query(q).").probabilities()
    with pytest.raises(tablog.InvalidValue):
        Model.from_string("1.5::a. query(a).")
    with pytest.raises(tablog.IOError):
        Model.load("/nonexistent/model.pl")
    with pytest.raises(ValueError):
        Model(timeout=float("nan"))


def test_timeout_stops_compilation():
    m = Model.from_string(slow_to_compile(), timeout=1.0)
    started = time.monotonic()
    with pytest.raises(tablog.CompilationLimit) as e:
        m.probabilities()
    assert "ran out of time" in e.value.message
    assert time.monotonic() - started < 60


def test_ctrl_c_interrupts_a_run_and_the_model_stays_usable():
    # A process started in the background of a non-interactive shell inherits SIGINT
    # ignored, and Python then never raises KeyboardInterrupt: install Python's own handler.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    m = Model.from_string(slow_to_compile())
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    started = time.monotonic()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            m.probabilities()
    finally:
        timer.join()
        signal.signal(signal.SIGINT, previous)
    assert time.monotonic() - started < 60
    assert m.probabilities(queries=["edge(0,X)"])


def test_runs_release_the_gil():
    m = Model.from_string(slow_to_compile(), timeout=2.0)
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.01)

    t = threading.Thread(target=tick)
    t.start()
    with pytest.raises(tablog.CompilationLimit):
        m.probabilities()
    stop.set()
    t.join()
    # About 200 ticks in 2 s if the GIL was free; a held GIL would allow one or two.
    assert len(ticks) > 50


def test_docstring_examples():
    import doctest

    import tablog._model

    for module in (tablog, tablog._model):
        failed, tried = doctest.testmod(module)
        assert tried > 0 and failed == 0, module.__name__


def test_bounds_exact_when_the_compilation_finishes():
    m = Model.from_string(ALARM)
    b = m.bounds()
    assert b.exact and b.note == ""
    exact = m.probabilities()
    for t, (lo, hi) in b.items():
        assert lo == pytest.approx(exact[t]) and hi == pytest.approx(exact[t])
    lo, hi = b["alarm"]
    assert lo <= hi


def test_bounds_past_the_exact_wall_contain_the_answer():
    # With no time for exact compilation, the search alone bounds the query.
    m = Model.from_string("0.3::a. 0.6::b. c :- a. c :- b. query(c).")
    b = m.bounds(exact_share=0.0, gap=0.0)
    (lo, hi), = b.values()
    assert lo - 1e-9 <= 0.72 <= hi + 1e-9
    with pytest.raises(ValueError):
        m.bounds(gap=2)


def test_estimates_under_rare_evidence(root):
    # Evidence of probability 1e-6: rejection gives up, the chain and the weights do not.
    m = Model.load(root / "examples" / "rare_evidence.pl")
    exact = m.probabilities()
    for method in ("mh", "likelihood"):
        estimates = m.estimate(n=20000, seed=3, method=method)
        assert set(estimates) == set(exact)
        for t, e in estimates.items():
            assert abs(e.probability - exact[t]) < 4 * e.std_error + 1e-3
        assert e.interval[0] <= e.probability <= e.interval[1]
    with pytest.raises(tablog.InconsistentEvidenceError):
        m.estimate(n=100, method="rejection")
    with pytest.raises(ValueError):
        m.estimate(n=10, method="gibbs")
    with pytest.raises(ValueError):
        m.sample(n=10, method="likelihood")
    chain = m.sample(n=200, seed=1, method="mh")
    assert len(chain) == 200


def test_cut_strategy_search_has_an_upper_bound():
    s = Model.from_string("?::d. 0.5::p. w :- d, p. utility(w, 3). utility(d, -1).").decide()
    assert s.upper_bound is None and s.exact
