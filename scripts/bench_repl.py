#!/usr/bin/env python3
"""The REPL's one-input changes against a run from scratch (issue 7's acceptance benchmark).

usage: scripts/bench_repl.py [--tablog PATH] [--clauses N] [--changes K] [--repeat R]

Input: a generated program of N probabilistic edges and N facts (target/bench/repl_N.pl), whose
one query reaches only three clauses, so a run is dominated by parsing and lowering the file.
Output: the wall time of `tablog FILE` (from scratch) and of `tablog repl FILE` with no input
(the load), and per scenario the time of one change plus its query, measured inside the REPL:
`:time on` prints `% total: T s` after each input (the whole input: the session copy, the
stages, the cache), and after `:load` and a first `?- two(n1, Z).` the K changes' totals are
summed and divided by K; the speed-up is scratch / per change. Scenarios:

- fact, queried predicate: `0.5::edge(n1, mI).` + the query (the cache entry is forgotten);
- repeated query: the query again, nothing changed (the REPL reuses its ground program and circuit);
- fact, unrelated predicate: `node(mI).` + the query (`node` is outside the query's closure: reused);
- evidence change: `:evidence edge(nI, nI+1) true|false` (a new evidence set each time) + the query.

Each time is the median of R runs (default 3). Default binary: target/debug/tablog (build it
first).
"""

import argparse
import statistics
import subprocess
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def program(n: int) -> Path:
    path = ROOT / "target" / "bench" / f"repl_{n}.pl"
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"0.{(i * 7919) % 1000:03d}::edge(n{i},n{i + 1})." for i in range(n)]
    lines += [f"node(n{i})." for i in range(n)]
    lines += ["two(X,Z) :- edge(X,Y), edge(Y,Z).", "evidence(edge(n1,n2), true).", "query(two(n1,Z))."]
    path.write_text("\n".join(lines) + "\n")
    return path


REPEAT = 3


def wall(cmd: list, stdin: str) -> float:
    times = []
    for _ in range(REPEAT):
        start = time.perf_counter()
        subprocess.run(cmd, input=stdin.encode(), stdout=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


SCENARIOS = [
    ("fact, queried predicate", lambda i: f"0.5::edge(n1, m{i}).\n?- two(n1, Z).\n"),
    ("repeated query", lambda i: "?- two(n1, Z).\n"),
    ("fact, unrelated predicate", lambda i: f"node(m{i}).\n?- two(n1, Z).\n"),
    ("evidence change", lambda i: f":evidence edge(n{i + 3}, n{i + 4}) {'true' if i % 2 else 'false'}\n?- two(n1, Z).\n"),
]


def totals(cmd: list, stdin: str) -> list:
    """The `% total: T s` lines of one REPL run with `:time on` (one per timed input)."""
    out = subprocess.run(cmd, input=(":time on\n" + stdin).encode(), capture_output=True, check=True).stdout.decode()
    return [float(line.split()[2]) for line in out.splitlines() if line.startswith("% total: ")]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tablog", default=str(ROOT / "target" / "debug" / "tablog"))
    ap.add_argument("--clauses", type=int, default=20000)
    ap.add_argument("--changes", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    global REPEAT
    REPEAT = args.repeat
    path = str(program(args.clauses))
    first = "?- two(n1, Z).\n"
    scratch = wall([args.tablog, path], "")
    load = wall([args.tablog, "repl", path], "")
    print(f"program: {path} ({2 * args.clauses + 3} clauses)")
    print(f"from scratch: {scratch:.3f} s (wall, median of {REPEAT})")
    print(f"repl load: {load:.3f} s")
    print("| input after :load and the first query | per input (clause + query) | speed-up over scratch |")
    print("|---|---|---|")
    for name, make in SCENARIOS:
        inputs = "".join(make(i) for i in range(args.changes))
        runs = []
        for _ in range(REPEAT):
            t = totals([args.tablog, "repl", path], first + inputs)
            runs.append(sum(t[1:]) / args.changes)  # t[0] is the first query
        per_input = statistics.median(runs)
        print(f"| {name} | {per_input * 1000:.2f} ms | {scratch / per_input:.0f}x |")


if __name__ == "__main__":
    main()
