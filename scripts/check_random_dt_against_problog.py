#!/usr/bin/env python3
"""Random DTProbLog programs, solved by reference ProbLog 2.3 (`problog dt`, exhaustive and
`-s local`) and by tablog (a developer tool; never run by tests or CI).

usage: scripts/check_random_dt_against_problog.py PROBLOG TABLOG [--n N] [--seed S] [--keep DIR]
Each program has a few decisions (facts, and a decision clause with a variable), probabilistic
facts, rules that use decisions (some guarded by another decision, so that strategies tie),
negation, utilities with small integer rewards on rules, decisions and negated atoms (one per
atom, see `generate` for the ProbLog quirks left out), and sometimes evidence. The strategy (every
decision's value) and the score (to 1e-9) are compared for both searches; the programs that
differ are listed (and kept in DIR with `--keep`).
"""
import os, random, re, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_against_problog import options  # noqa: E402

def generate(r):
    lines = []
    nd = r.randint(2, 5)
    decisions = ["d%d" % i for i in range(nd)]
    lines += ["?::%s." % d for d in decisions]
    if r.random() < 0.4:
        lines += ["item(1).", "item(2).", "?::buy(X) :- item(X)."]
        decisions += ["buy(1)", "buy(2)"]
    nf = r.randint(1, 3)
    facts = ["p%d" % i for i in range(nf)]
    lines += ["%.1f::%s." % (r.choice([0.2, 0.3, 0.5, 0.6, 0.9]), f) for f in facts]
    rules = []
    for k in range(r.randint(1, 4)):
        body = r.sample(decisions, r.randint(1, min(2, len(decisions))))
        # A rule of one literal is the same ground node as that literal, and problog dt then
        # prints the rule's name for the decision (`r1: 1` for d1): not compared here.
        if len(body) == 1 or r.random() < 0.6:
            body.append(r.choice(facts))
        if r.random() < 0.3:
            body[0] = "\\+ " + body[0]
        lines.append("r%d :- %s." % (k, ", ".join(body)))
        rules.append("r%d" % k)
    utilities = []
    targets = rules + decisions
    signs = {}
    for _ in range(r.randint(1, 5)):
        t = r.choice(targets)
        # Not both signs of one atom: problog dt counts those utilities twice (a documented
        # difference, golden dt/both_signs.pl).
        negated = signs.setdefault(t, r.random() < 0.2)
        t = "\\+ " + t if negated else t
        utilities.append("utility(%s, %d)." % (t, r.choice([-3, -2, -1, 0, 1, 2, 4, 5])))
    r.shuffle(utilities)
    lines += utilities
    if r.random() < 0.2:
        lines.append("evidence(%s, true)." % r.choice(facts))
    return "\n".join(lines) + "\n"

def solve(cmd, path, local):
    args = cmd + ["dt", path] + (["-s", "local"] if local else [])
    try:
        out = subprocess.run(args, capture_output=True, text=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None, "timeout"
    choices, score = {}, None
    for line in out.stdout.splitlines():
        m = re.match(r"\s*(.+?):\s+(\S+)\s*$", line)
        if line.startswith("SCORE: "):
            score = float(line[len("SCORE: "):])
        elif m:
            choices[m.group(1).replace(" ", "")] = m.group(2)
    if score is None:
        lines = (out.stdout + out.stderr).strip().splitlines()
        return None, lines[-1] if lines else "?"
    return (choices, score), None

def main():
    opt, (problog, tablog) = options(sys.argv[1:], {"--n": "200", "--seed": "0", "--keep": None})
    r = random.Random(int(opt["--seed"]))
    work = opt["--keep"] or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    agree = differ = both_fail = 0
    for n in range(int(opt["--n"])):
        path = os.path.join(work, "dt%d.pl" % n)
        open(path, "w").write(generate(r))
        bad = []
        for local in (False, True):
            theirs, their_err = solve([problog], path, local)
            ours, our_err = solve([tablog], path, local)
            name = "local" if local else "exact"
            if their_err or our_err:
                if not (their_err and our_err):
                    bad.append("%s: problog %s | tablog %s" % (name, their_err or theirs, our_err or ours))
                else:
                    both_fail += 1
            elif theirs[0] != ours[0] or abs(theirs[1] - ours[1]) > 1e-9:
                bad.append("%s: problog %s | tablog %s" % (name, theirs, ours))
        if bad:
            differ += 1
            print("DIFF %s: %s" % (path, "; ".join(bad)))
        else:
            agree += 1
            if not opt["--keep"]:
                os.remove(path)
    print("%d agree (%d searches rejected by both), %d differ" % (agree, both_fail, differ))

if __name__ == "__main__":
    main()
