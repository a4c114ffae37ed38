#!/usr/bin/env python3
"""Checks golden cases against reference ProbLog 2.3 (a developer tool; never run by tests or CI).

usage: scripts/check_against_problog.py [PROBLOG] [CASE.pl ...]
Default: every tests/golden/**/*.pl with `problog` from PATH. For each case it runs ProbLog with
`--format prolog` and compares its numbers with the `----- QUERIES` section of the sibling
`.expected` file (absolute tolerance 1e-9); for `----- ERROR` cases it compares the error class.
A case with a `% task: dt [local]` or `% task: map [marginal]` line runs `problog dt [-s local]`
or `problog map` and is compared with the `----- DECISIONS` section (decisions exactly, SCORE
to 1e-9). A case whose first or second line starts `% differs from ProbLog 2.3:` is skipped.
"""
import glob, os, re, subprocess, sys

def problog_run(problog, path):
    try:
        r = subprocess.run([problog, path, "--format", "prolog"], capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None, "timeout"
    vals = {}
    for line in r.stdout.splitlines():
        m = re.match(r"problog_result\((.*), ([^,]*)\)\.$", line.strip())
        if m:
            vals[m.group(1)] = float(m.group(2))
    err = None
    if r.returncode != 0:
        last = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
        m = re.match(r"(\w+):", last)
        err = m.group(1) if m else "error"
    return vals, err

def task_of(path):
    for line in open(path):
        if line.startswith("% task:"):
            return line[len("% task:"):].split()
    return []

def problog_strategy(problog, path, task):
    cmd = [problog, task[0], path] + (["-s", "local"] if task[1:] == ["local"] else [])
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None, "timeout"
    vals = {}
    for line in r.stdout.splitlines():
        if line.startswith("SCORE: "):
            vals["SCORE"] = float(line[len("SCORE: "):])
        elif ":\t" in line:
            name, value = line.rsplit(":\t", 1)
            vals[name.strip()] = float(value)
    err = None if "SCORE" in vals else (r.stdout.strip().splitlines() or ["error"])[-1].split(":")[0]
    return vals, err

def expected_of(path):
    text = open(path[:-3] + ".expected").read()
    if text.startswith("----- ERROR"):
        m = re.search(r"(\w+): ", text)
        return None, m.group(1) if m else "?"
    if text.startswith("----- QUERIES") or text.startswith("----- DECISIONS"):
        vals = {}
        for line in text.splitlines()[1:]:
            name, value = line.rsplit(": ", 1)
            vals[name] = float(value)
        return vals, None

def main():
    args = sys.argv[1:]
    problog = "problog"
    if args and not args[0].endswith(".pl"):
        problog, args = args[0], args[1:]
    root = os.path.join(os.path.dirname(__file__), "..", "tests", "golden")
    files = args or sorted(f for f in glob.glob(os.path.join(root, "**", "*.pl"), recursive=True) if not f.endswith(".inc.pl"))
    bad = 0
    for f in files:
        with open(f) as fh:
            head = [fh.readline(), fh.readline()]
        differs = [l for l in head if l.startswith("% differs from ProbLog 2.3:")]
        if differs:
            print(f"note {os.path.relpath(f, root)}: {differs[0][len('% differs from ProbLog 2.3:'):].strip()}")
            continue
        ours, our_err = expected_of(f)
        task = task_of(f)
        theirs, their_err = problog_strategy(problog, f, task) if task else problog_run(problog, f)
        if ours is not None:
            ok = their_err is None and set(theirs) == set(ours) and all(abs(ours[k] - theirs[k]) <= 1e-9 for k in ours)
            detail = "" if ok else f"  ours={ours} problog={theirs} err={their_err}"
        else:
            ok = their_err is not None
            detail = f"  ours={our_err} problog={their_err}"
        bad += not ok
        print(f"{'ok  ' if ok else 'DIFF'} {os.path.relpath(f, root)}{detail}")
    print(f"{len(files) - bad} agree, {bad} differ")
    return 1 if bad else 0

if __name__ == "__main__":
    sys.exit(main())
