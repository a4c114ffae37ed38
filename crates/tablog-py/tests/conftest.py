"""Shared helpers of the Python tests (run with `pytest crates/tablog-py/tests`)."""

import pathlib

import pytest

#: The repository root (the tests read its examples/ and golden corpus).
ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture
def root() -> pathlib.Path:
    return ROOT


def slow_to_compile() -> str:
    """A random graph whose `path(0,1)` grounds in milliseconds but compiles for minutes
    (the same graph as crates/tablog/tests/repl.rs)."""
    state = 3
    lines = []
    mask = (1 << 64) - 1
    for i in range(26):
        for j in range(26):
            state = (state * 6364136223846793005 + 1442695040888963407) & mask
            if i != j and (state >> 33) % 4 == 0:
                lines.append(f"0.5::edge({i},{j}).")
    lines.append("path(X,Y) :- edge(X,Y).")
    lines.append("path(X,Y) :- edge(X,Z), path(Z,Y).")
    lines.append("query(path(0,1)).")
    return "\n".join(lines) + "\n"
