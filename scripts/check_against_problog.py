#!/usr/bin/env python3
"""Checks golden cases against reference ProbLog 2.3 (a developer tool; never run by tests or CI).

usage: scripts/check_against_problog.py [PROBLOG] [CASE.pl ...]
Default: every crates/tablog/tests/golden/**/*.pl with `problog` from PATH. For each case it runs ProbLog with
`--format prolog` and compares its numbers with the `----- QUERIES` section of the sibling
`.expected` file (absolute tolerance 1e-9); for `----- ERROR` cases it compares the error class.
A case with a `% task: dt [local]` or `% task: map [marginal]` line runs `problog dt [-s local]`
or `problog map` and is compared with the `----- DECISIONS` section (decisions exactly, SCORE
to 1e-9); `% task: lfi EXAMPLES ARGS` runs `problog lfi` (a CSV table converted to .ev) and
compares the parameters by name (to 1e-7, ProbLog prints 8 decimals; ProbLog's order of keyed
parameters follows a Python set) and the iterations;
`% task: mpe` runs `problog mpe` and compares the signed atoms and the probability (to 1e-9);
`% task: explain` runs `problog explain` and compares, per query, the `% P=` value of each
proof in order and the probabilities (to 1e-8: ProbLog prints 8 digits; choice names differ,
see ARCHITECTURE.md). A case whose first or second line starts `% differs from ProbLog 2.3:`
is skipped.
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

def split_top(text):
    """Splits `a, f(b, c), d` at top-level commas."""
    out, depth, cur = [], 0, ""
    for ch in text:
        if ch in "([":
            depth += 1
        elif ch in ")]":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out

def csv_to_ev(path):
    """A CSV example table as a temporary .ev file (ProbLog reads only .ev)."""
    import csv, tempfile
    rows = list(csv.reader(open(path)))
    header, chunks = rows[0], []
    for row in rows[1:]:
        lines = ["evidence(%s,%s)." % (a, "true" if v.strip() in ("1", "true") else "false")
                 for a, v in zip(header, row) if v.strip()]
        if lines:
            chunks.append("\n".join(lines))
    f = tempfile.NamedTemporaryFile("w", suffix=".ev", delete=False)
    f.write("\n---\n".join(chunks) + "\n")
    f.close()
    return f.name

def options(args, defaults):
    """Takes `--name value` options with the given defaults out of `args`; returns them and the
    positional arguments left."""
    args, opt = list(args), dict(defaults)
    for k in defaults:
        if k in args:
            i = args.index(k)
            opt[k] = args[i + 1]
            del args[i:i + 2]
    return opt, args

def by_name(pairs):
    """Learned parameters keyed `name#k` (the k-th parameter of that name): ProbLog lists keyed
    parameters in the order of a Python set, which changes from run to run for atom keys."""
    vals, seen = {}, {}
    for n, w in pairs:
        n = n.replace(" ", "")
        seen[n] = seen.get(n, -1) + 1
        vals["%s#%d" % (n, seen[n])] = w
    return vals

def problog_lfi(problog, path, args):
    ev = os.path.join(os.path.dirname(path), args[0])
    if ev.endswith(".csv"):
        ev = csv_to_ev(ev)
    try:
        r = subprocess.run([problog, "lfi", path, ev] + args[1:], capture_output=True, text=True, timeout=300)
    except subprocess.TimeoutExpired:
        return None, "timeout"
    # ProbLog prints its warnings (skipped examples) on stdout too: the result is the last line.
    found = [re.match(r"(\S+) \[(.*?)\] \[(.*)\] (\d+)$", l) for l in r.stdout.splitlines()]
    m = next((x for x in reversed(found) if x), None)
    if not m:
        return None, (r.stdout.strip().splitlines() or ["error"])[-1]
    weights = [float(w) for w in split_top(m.group(2))]
    names = split_top(m.group(3))
    vals = by_name(zip(names, weights))
    vals["ITERATIONS"] = float(m.group(4))
    return vals, None

def problog_mpe(problog, path):
    try:
        r = subprocess.run([problog, "mpe", path], capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None, "timeout"
    vals = {}
    for line in r.stdout.splitlines():
        if line.startswith("% Probability: "):
            vals["PROBABILITY"] = float(line[len("% Probability: "):])
        elif line.startswith("\\+"):
            vals[line[2:]] = 0.0
        elif line.strip():
            vals[line.strip()] = 1.0
    return (vals, None) if "PROBABILITY" in vals else (None, (r.stdout.strip().splitlines() or ["error"])[-1].split(":")[0])

def problog_explain(problog, path):
    try:
        r = subprocess.run([problog, "explain", path], capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None, "timeout"
    if "Probabilities\n" not in r.stdout:
        return None, (r.stdout.strip().splitlines() or ["error"])[-1].split(":")[0]
    proofs, probabilities = r.stdout.split("Proofs\n------\n", 1)[1].split("Probabilities\n-------------\n")
    vals, index = {}, {}
    for line in proofs.splitlines():
        m = re.match(r"(.*?) :- .*  % P=(\S+)$", line)
        if m:
            i = index[m.group(1)] = index.get(m.group(1), -1) + 1
            vals["%s#%d" % (m.group(1), i)] = float(m.group(2))
    for line in probabilities.splitlines():
        if ":\t" in line:
            name, value = line.rsplit(":\t", 1)
            vals["P(%s)" % name.strip()] = float(value)
    return vals, None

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
    if text.startswith("----- MPE"):
        vals = {}
        for line in text.splitlines()[1:]:
            name, value = line.rsplit(": ", 1)
            vals[name] = float(value)
        return vals, None
    if text.startswith("----- PROOFS"):
        vals, index = {}, {}
        for line in text.splitlines()[1:]:
            head, value = line.rsplit(": ", 1)
            if head.startswith("P(") and " | " not in head:
                vals[head] = float(value)
            elif " :- " in head and not head.endswith((" :- true", " :- fail")):
                q = head.split(" :- ", 1)[0]
                i = index[q] = index.get(q, -1) + 1
                vals["%s#%d" % (q, i)] = float(value)
        return vals, None
    if text.startswith("----- PARAMETERS"):
        pairs = [line.rsplit(": ", 1) for line in text.splitlines()[1:]]
        vals = by_name((n, float(v)) for n, v in pairs if n != "ITERATIONS")
        vals.update({n: float(v) for n, v in pairs if n == "ITERATIONS"})
        return vals, None

def main():
    args = sys.argv[1:]
    problog = "problog"
    if args and not args[0].endswith(".pl"):
        problog, args = args[0], args[1:]
    root = os.path.join(os.path.dirname(__file__), "..", "crates", "tablog", "tests", "golden")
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
        if task and task[0] == "lfi":
            theirs, their_err = problog_lfi(problog, f, task[1:])
        elif task == ["mpe"]:
            theirs, their_err = problog_mpe(problog, f)
        elif task == ["explain"]:
            theirs, their_err = problog_explain(problog, f)
        elif task:
            theirs, their_err = problog_strategy(problog, f, task)
        else:
            theirs, their_err = problog_run(problog, f)
        # ProbLog prints learned weights rounded to 8 decimals.
        tolerance = 1e-7 if task and task[0] == "lfi" else 1e-8 if task == ["explain"] else 1e-9
        if ours is not None:
            ok = their_err is None and set(theirs) == set(ours) and all(abs(ours[k] - theirs[k]) <= tolerance for k in ours)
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
