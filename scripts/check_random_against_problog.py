#!/usr/bin/env python3
"""Runs the reference ProbLog and tablog on a directory of programs and compares the answers
(a developer tool; never run by tests or CI).

usage: scripts/check_random_against_problog.py PROBLOG TABLOG DIR [--limit N]
Typical use, with the SLD oracle's random programs:
    mkdir -p /tmp/oracle && TABLOG_ORACLE_DUMP=/tmp/oracle TABLOG_ORACLE_PROGRAMS=500 \\
        cargo test --release -p tablog-core --test sld_oracle
    scripts/check_random_against_problog.py ~/venv/bin/problog target/release/tablog /tmp/oracle
Both run with `--format prolog` (read by check_against_problog.problog_run). Prints one line per
program that differs (answers to 1e-9, or one side failing) and a summary.
"""
import glob, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_against_problog import problog_run  # noqa: E402

def main():
    args = sys.argv[1:]
    limit = None
    if "--limit" in args:
        i = args.index("--limit")
        limit = int(args[i + 1])
        del args[i:i + 2]
    problog, tablog, directory = args
    files = sorted(glob.glob(os.path.join(directory, "*.pl")), key=lambda f: (len(f), f))[:limit]
    same = differ = 0
    for f in files:
        pv, pe = problog_run(problog, f)
        tv, te = problog_run(tablog, f)
        if pe or te:
            ok = pe is not None and te is not None
            detail = "errors: problog %s, tablog %s" % (pe, te)
        else:
            keys = set(pv) | set(tv)
            ok = all(abs(pv.get(k, 0.0) - tv.get(k, 0.0)) <= 1e-9 for k in keys)
            detail = "problog %s tablog %s" % (pv, tv)
        if ok:
            same += 1
        else:
            differ += 1
            print("DIFF %s: %s" % (f, detail))
    print("%d agree, %d differ" % (same, differ))

if __name__ == "__main__":
    main()
