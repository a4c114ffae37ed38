#!/usr/bin/env python3
"""The REPL's one-fact change against a run from scratch (issue 7's acceptance benchmark).

usage: scripts/bench_repl.py [--tablog PATH] [--clauses N] [--changes K]

Input: a generated program of N probabilistic edges and N facts (target/bench/repl_N.pl), whose
one query reaches only three clauses, so a run is dominated by parsing and lowering the file.
Output: the wall time of `tablog FILE` (from scratch), of `tablog repl FILE` with no input (the
load), and with K inputs `0.5::edge(n1, mI).` + `?- two(n1, Z).`; the per-change time is
(with inputs - load) / K, and the speed-up is scratch / per-change. Each time is the median of
three runs. Default binary: target/debug/tablog (build it first).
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


def wall(cmd: list, stdin: str) -> float:
    times = []
    for _ in range(3):
        start = time.perf_counter()
        subprocess.run(cmd, input=stdin.encode(), stdout=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tablog", default=str(ROOT / "target" / "debug" / "tablog"))
    ap.add_argument("--clauses", type=int, default=20000)
    ap.add_argument("--changes", type=int, default=20)
    args = ap.parse_args()
    path = str(program(args.clauses))
    changes = "".join(f"0.5::edge(n1, m{i}).\n?- two(n1, Z).\n" for i in range(args.changes))
    scratch = wall([args.tablog, path], "")
    load = wall([args.tablog, "repl", path], "")
    with_changes = wall([args.tablog, "repl", path], changes)
    per_change = max(with_changes - load, 1e-9) / args.changes
    print(f"program: {path} ({2 * args.clauses + 3} clauses)")
    print(f"from scratch: {scratch:.3f} s")
    print(f"repl load: {load:.3f} s")
    print(f"one fact + query in the repl: {per_change * 1000:.1f} ms (mean of {args.changes})")
    print(f"speed-up: {scratch / per_change:.1f}x")


if __name__ == "__main__":
    main()
