#!/usr/bin/env python3
"""Compares tablog's answer names with ProbLog 2.3's on random non-ground programs (a developer
tool; never run by tests or CI, which may not call ProbLog).

usage: scripts/random_names_vs_problog.py PROBLOG_PYTHON [--mode MODE] [--seeds A-B] [--tablog BIN] [-v]

PROBLOG_PYTHON is a Python with `problog` installed (e.g. a venv's bin/python). Each seed gives a
small deterministic program of four predicates with facts and rules over variables, `_`,
compounds and constants, bodies of calls, `=`, `var/nonvar`, `==`/`\\==`, `\\+`, disjunctions
and `true`, and queries with free variables (plus, now and then, `clause/2` of a predicate).
Modes:
  gentle  no variable repeated inside a call or a query (ProbLog 2.3's repeated-variable bug,
          docs/conformance.md, changes its answers there) - the default;
  arith   gentle plus `is/2` and small integers;
  raw     repeated variables too (most differences are then ProbLog's bug);
  prob    gentle over the constants only, with probabilistic facts, annotated disjunctions,
          probabilistic rules and, now and then, evidence: the probabilities are compared
          too (to 1e-9: both printed with 9 decimals);
  probx   prob plus findall/3 with length/2 and sort/2, between/3 and arithmetic tests.
For every program both systems' answers are compared as `name: probability` lines. A program
counts as `same` (identical, or both stop with an error), `naming` (the same answers up to a
renaming of the variables, but other names: what tablog's ground/problog_names.rs is meant to
prevent), `answers` (other answers) or `error` (one of the two stops with an error).
Prints the counts; `-v` also names the programs that are not `same`.
"""
import json, os, random, re, subprocess, sys, tempfile

CONSTS = ["a", "b", "f(a)"]


def program(seed, mode):
    r = random.Random(seed)
    gentle = mode in ("gentle", "arith", "prob", "probx")
    arith = mode == "arith"
    prob = mode in ("prob", "probx")
    extra = mode == "probx"
    preds = [("p%d" % i, r.randint(1, 3)) for i in range(4)]

    def term(vs, depth=0):
        k = r.random()
        if prob:
            return r.choice(vs) if k < 0.4 and vs else r.choice(["a", "b", "c"])
        if k < 0.45 and vs:
            return r.choice(vs)
        if k < 0.55:
            return "_"
        if k < 0.75 and depth < 2:
            return "f(%s)" % term(vs, depth + 1)
        if k < 0.82 and depth < 2:
            return "g(%s,%s)" % (term(vs, depth + 1), term(vs, depth + 1))
        if arith and k < 0.87:
            return str(r.randint(0, 3))
        return r.choice(CONSTS)

    def call(name, arity, vs):
        if not gentle:
            return "%s(%s)" % (name, ",".join(term(vs) for _ in range(arity)))
        free, args = list(vs), []
        for _ in range(arity):
            k = r.random()
            if k < 0.5 and free:
                v = r.choice(free)
                free.remove(v)
                args.append(v)
            elif k < 0.7 and not prob:
                args.append("_")
            else:
                args.append(r.choice(CONSTS))
        return "%s(%s)" % (name, ",".join(args))

    lines = []
    for i, (name, arity) in enumerate(preds):
        for _ in range(r.randint(1, 3)):
            vs = ["X", "Y", "Z", "W"][: r.randint(1, 4)]
            head = "%s(%s)" % (name, ",".join(term(vs) for _ in range(arity)))
            lower = preds[:i]
            ground_head = not any(v in head for v in vs)
            if prob and ground_head and r.random() < 0.5:
                if r.random() < 0.3:
                    other = "%s(%s)" % (name, ",".join(r.choice(["a", "b", "c"]) for _ in range(arity)))
                    lines.append("%.2f::%s; %.2f::%s." % (r.uniform(0, 0.5), head, r.uniform(0, 0.5), other))
                else:
                    lines.append("%.2f::%s." % (r.uniform(0, 1), head))
                continue
            if not lower or r.random() < 0.35:
                if prob and not ground_head:
                    head = "%s(%s)" % (name, ",".join(r.choice(["a", "b", "c"]) for _ in range(arity)))
                lines.append(head + ".")
                continue
            body = []
            for _ in range(r.randint(1, 3)):
                k = r.random()
                if extra and r.random() < 0.2:
                    k = 0.89
                if k < 0.5:
                    body.append(call(*r.choice(lower), vs))
                elif k < 0.65:
                    body.append("%s = %s" % (r.choice(vs), term(vs)))
                elif k < 0.72:
                    body.append("%s(%s)" % (r.choice(["var", "nonvar"]), r.choice(vs)))
                elif k < 0.8:
                    body.append("%s %s %s" % (r.choice(vs), r.choice(["==", "\\=="]), term(vs)))
                elif k < 0.88:
                    body.append("\\+ " + call(*r.choice(lower), vs))
                elif k < 0.9 and extra:
                    q, qa = r.choice(lower)
                    v = r.choice(vs)
                    goal = call(q, qa, [v])
                    if r.random() < 0.5:
                        body.append("findall(%s, %s, L), length(L, N), N >= %d" % (v, goal, r.randint(0, 2)))
                    else:
                        body.append("findall(%s, %s, L0), sort(L0, L), L = [_|_]" % (v, goal))
                elif k < 0.92 and extra:
                    body.append("between(1, 3, N), N =< %d" % r.randint(0, 3))
                elif k < 0.9 and arith:
                    body.append("%s is %d %s %d" % (r.choice(vs), r.randint(-3, 3),
                                                    r.choice(["+", "*", "//", "-"]), r.randint(1, 3)))
                elif k < 0.94:
                    body.append("(%s = %s ; %s = %s)" % (r.choice(vs), term(vs), r.choice(vs), term(vs)))
                else:
                    body.append("true")
            if prob:
                # every head variable bound by a positive call, so answers are ground
                for v in vs:
                    if v in head:
                        body.insert(0, "dom(%s)" % v)
                if r.random() < 0.3:
                    head = "%.2f::%s" % (r.uniform(0, 1), head)
            lines.append("%s :- %s." % (head, ", ".join(body)))
    if prob:
        lines.append("dom(a). dom(b). dom(c).")
        if r.random() < 0.3:
            name, arity = r.choice(preds)
            lines.append("evidence(%s(%s), %s)." % (name, ",".join(r.choice(["a", "b", "c"]) for _ in range(arity)),
                                                    r.choice(["true", "false"])))
    for name, arity in preds:
        lines.append("query(%s(%s))." % (name, ",".join(["_"] * arity)))
        if arity > 1 and not gentle:
            lines.append("query(%s(%s))." % (name, ",".join(["A"] * arity)))
    if r.random() < 0.3 and not prob:
        name, arity = r.choice(preds)
        lines.append("query(clause(%s(%s), _))." % (name, ",".join(["_"] * arity)))
    return "\n".join(lines) + "\n"


PROBLOG_RUNNER = r'''
import signal, sys
from problog.program import PrologFile
from problog import get_evaluatable
def alarm(*_): raise TimeoutError()
signal.signal(signal.SIGALRM, alarm)
for path in sys.argv[1:]:
    try:
        signal.alarm(10)
        result = get_evaluatable().create_from(PrologFile(path), propagate_evidence=True).evaluate()
        signal.alarm(0)
        lines = sorted("%s: %.9f" % (k, v) for k, v in result.items())
    except BaseException as e:
        signal.alarm(0)
        lines = ["ERROR %s" % type(e).__name__]
    open(path[:-3] + ".problog", "w").write("\n".join(lines) + "\n")
'''


def canonical(name):
    seen = {}
    return re.sub(r"\b(X\d+|V_\d+)\b", lambda m: seen.setdefault(m.group(0), "V%d" % len(seen)), name)


def tablog_lines(tablog, path):
    try:
        out = subprocess.run([tablog, "--format", "json", path], capture_output=True, text=True, timeout=30)
    except subprocess.TimeoutExpired:
        return None
    if out.returncode != 0:
        return None
    results = json.loads(out.stdout)["results"]
    return sorted("%s: %.9f" % (r["query"], r["probability"]) for r in results)


def main():
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    python, mode, seeds, verbose = args[0], "gentle", (1, 1000), "-v" in args
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    tablog = os.path.join(root, "target", "release", "tablog")
    for i, a in enumerate(args):
        if a == "--mode":
            mode = args[i + 1]
        elif a == "--seeds":
            lo, hi = args[i + 1].split("-")
            seeds = (int(lo), int(hi))
        elif a == "--tablog":
            tablog = args[i + 1]
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for seed in range(seeds[0], seeds[1] + 1):
            path = os.path.join(tmp, "r%d.pl" % seed)
            open(path, "w").write(program(seed, mode))
            paths.append(path)
        subprocess.run([python, "-c", PROBLOG_RUNNER] + paths, check=True, stderr=subprocess.DEVNULL)
        counts = dict(same=0, naming=0, answers=0, error=0)
        for path in paths:
            reference = [l for l in open(path[:-3] + ".problog").read().splitlines() if l]
            problog_failed = reference[0].startswith("ERROR")
            ours = tablog_lines(tablog, path)
            if ours is None or problog_failed:
                kind = "same" if ours is None and problog_failed else "error"
            elif ours == reference:
                kind = "same"
            elif sorted(map(canonical, ours)) == sorted(map(canonical, reference)):
                kind = "naming"
            else:
                kind = "answers"
            counts[kind] += 1
            if verbose and kind != "same":
                print(kind, os.path.basename(path))
                if kind == "naming":
                    print(open(path).read())
    print(mode, "seeds %d-%d:" % seeds, counts)


if __name__ == "__main__":
    main()
