"""The Python API gives the CLI's numbers on the golden corpus: every marginal-probability and
DTProbLog case of crates/tablog/tests/golden (their `.expected` files are the CLI's output,
checked against ProbLog 2.3), loaded with `Model.load`."""

import os
import pathlib

import pytest

import tablog
from conftest import ROOT

GOLDEN = ROOT / "crates" / "tablog" / "tests" / "golden"


def cases(kind):
    out = []
    for pl in sorted(GOLDEN.rglob("*.pl")):
        if pl.name.endswith(".inc.pl"):
            continue
        expected = pl.with_suffix(".expected")
        if not expected.exists():
            continue
        task = next((l[len("% task:"):].strip() for l in pl.read_text().splitlines() if l.startswith("% task:")), "prob")
        text = expected.read_text()
        if kind == "prob" and task == "prob" and text.startswith("----- QUERIES"):
            out.append(pl)
        if kind == "dt" and task == "dt" and text.startswith("----- DECISIONS"):
            out.append(pl)
    return out


def pairs(text):
    for line in text.splitlines()[1:]:
        name, _, value = line.rpartition(": ")
        yield name, value


@pytest.mark.parametrize("case", cases("prob"), ids=lambda p: str(p.relative_to(GOLDEN)))
def test_probabilities_equal_the_clis(case):
    os.chdir(case.parent)
    got = tablog.Model.load(case).probabilities()
    expected = dict(pairs(case.with_suffix(".expected").read_text()))
    assert {str(k) for k in got} == set(expected)
    for k, p in got.items():
        assert p == pytest.approx(float(expected[str(k)]), abs=1e-9), str(k)


@pytest.mark.parametrize("case", cases("dt"), ids=lambda p: str(p.relative_to(GOLDEN)))
def test_strategies_equal_the_clis(case):
    os.chdir(case.parent)
    strategy = tablog.Model.load(case).decide()
    expected = list(pairs(case.with_suffix(".expected").read_text()))
    score = float(dict(expected)["SCORE"])
    decisions = {k: v for k, v in expected if k != "SCORE"}
    assert strategy.score == pytest.approx(score, abs=1e-9)
    assert {str(k): str(int(v)) for k, v in strategy.choices.items()} == decisions


def test_the_corpus_is_found():
    assert len(cases("prob")) > 150 and len(cases("dt")) > 10
