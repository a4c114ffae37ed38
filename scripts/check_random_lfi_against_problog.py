#!/usr/bin/env python3
"""Random learning-from-interpretations programs, learned by reference ProbLog 2.3 and by tablog
(a developer tool; never run by tests or CI).

usage: scripts/check_random_lfi_against_problog.py PROBLOG TABLOG [--n N] [--seed S] [--keep DIR]
                                                 [--only FORMS] [--programs]
Each program mixes the annotated forms ProbLog accepts: tunable facts with random and fixed
starts, keyed parameters (`t(_,X)::g(X) :- d(X).`, keys only in the body), annotated
disjunctions (propositional, with variables, with heads bound by the body, with fixed heads
beside tunable ones), tunable rules, negation and a recursive (cyclic) reachability relation;
its examples observe random atoms. Both learners run with `-s 1`; the learned parameters are
compared by name (a name's values in order) to 1e-6, and the programs that differ are listed
(and kept in DIR with `--keep`). `--only` restricts the forms (comma list of the keys of FORMS); `--programs` also compares the
learned programs (`-O`) clause by clause, without layout, comments or the order of heads, with
numbers to 6 decimals.
"""
import os, random, re, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from check_against_problog import options, split_top  # noqa: E402

DOM = ["1", "2", "3"]

def tunable_facts(r, p):
    for i in range(r.randint(1, 3)):
        init = "_" if r.random() < 0.7 else "%.1f" % r.choice([0.2, 0.5, 0.8])
        p.atoms.append("f%d" % i)
        p.lines.append("t(%s)::f%d." % (init, i))

def keyed(r, p):
    p.lines.append("t(_,X)::g(X) :- d(X).")
    p.atoms += ["g(%s)" % x for x in DOM]
    if r.random() < 0.5:
        p.lines.append("t(_,I)::pick :- d(I).")
        p.atoms.append("pick")

def ad_plain(r, p):
    n = r.randint(2, 3)
    heads = []
    for i in range(n):
        ann = "t(_)" if r.random() < 0.8 else "%.1f" % r.choice([0.1, 0.2])
        heads.append("%s::c%d" % (ann, i))
        p.atoms.append("c%d" % i)
    if not any(h.startswith("t(") for h in heads):
        heads[0] = "t(_)" + heads[0][heads[0].index("::"):]
    p.lines.append("; ".join(heads) + ".")

def ad_vars(r, p):
    n = r.randint(2, 3)
    heads = ["t(_)::e%d(X)" % i for i in range(n)]
    if r.random() < 0.3:
        heads[-1] = "0.1::e%d(X)" % (n - 1)
    p.lines.append("; ".join(heads) + " :- d(X).")
    p.atoms += ["e%d(%s)" % (i, x) for i in range(n) for x in DOM[:2]]

def ad_body_bound(r, p):
    p.lines.append("t(_)::red(S); t(_)::blue(T) :- S = T, between(1,2,S).")
    p.atoms += ["red(1)", "red(2)", "blue(1)", "blue(2)"]

def rules(r, p):
    facts = [a for a in p.atoms if re.match(r"f\d$", a)] or ["f0"]
    if "f0" not in p.atoms:
        p.lines.append("t(_)::f0.")
        p.atoms.append("f0")
    for j in range(r.randint(1, 2)):
        body = [r.choice(facts)]
        if r.random() < 0.5:
            body.append("\\+ " + r.choice(facts))
        ann = "t(_)::" if r.random() < 0.6 else "0.7::" if r.random() < 0.5 else ""
        p.lines.append("%sh%d :- %s." % (ann, j, ", ".join(body)))
        p.atoms.append("h%d" % j)

def cyclic(r, p):
    nodes = ["a", "b", "c"]
    edges = set()
    for _ in range(r.randint(3, 5)):
        x, y = r.sample(nodes, 2)
        edges.add((x, y))
    for x, y in sorted(edges):
        ann = "t(_)" if r.random() < 0.7 else "0.6"
        p.lines.append("%s::edge(%s,%s)." % (ann, x, y))
    if not any(l.startswith("t(") and "edge" in l for l in p.lines):
        x, y = sorted(edges)[0]
        p.lines = [l for l in p.lines if not l.startswith("0.6::edge(%s,%s)" % (x, y))]
        p.lines.append("t(_)::edge(%s,%s)." % (x, y))
    p.lines.append("path(X,Y) :- edge(X,Y).")
    p.lines.append("path(X,Y) :- edge(X,Z), path(Z,Y).")
    p.atoms += ["path(%s,%s)" % (x, y) for x in nodes for y in nodes]

def keyed_ad(r, p):
    p.lines.append("t(_,X)::k0(X); t(_,X)::k1(X) :- d(X).")
    p.atoms += ["k%d(%s)" % (i, x) for i in range(2) for x in DOM]

def var_rules(r, p):
    p.lines.append("t(_)::q(X) :- d(X), \\+ blocked(X).")
    p.lines.append("0.4::blocked(2).")
    p.lines.append("t(_)::s(X) :- q(X).")
    p.lines.append("some :- s(_).")
    p.atoms += ["q(%s)" % x for x in DOM] + ["s(1)", "s(3)", "some", "blocked(2)"]

FORMS = {"facts": tunable_facts, "keyedad": keyed_ad, "varrules": var_rules, "keyed": keyed, "ad": ad_plain, "advars": ad_vars,
         "adbound": ad_body_bound, "rules": rules, "cyclic": cyclic}

class Program:
    def __init__(self):
        self.lines = ["d(%s)." % x for x in DOM]
        self.atoms = []

def generate(r, forms):
    p = Program()
    chosen = [f for f in forms if r.random() < 0.5] or [r.choice(forms)]
    for f in chosen:
        FORMS[f](r, p)
    examples = []
    for _ in range(r.randint(1, 5)):
        k = r.randint(1, min(4, len(p.atoms)))
        obs = r.sample(p.atoms, k)
        examples.append("\n".join("evidence(%s,%s)." % (a, r.choice(["true", "false"])) for a in obs))
    return "\n".join(p.lines) + "\n", "\n---\n".join(examples) + "\n"

def clauses(path):
    """The learned program's clauses as a set of texts without layout or comments, each
    disjunction's heads sorted (ProbLog writes fixed heads last)."""
    text = re.sub(r"%.*", "", open(path).read()) if os.path.exists(path) else ""
    out = set()
    for c in re.split(r"\.\s", text + " "):
        c = re.sub(r"\s", "", c)
        c = re.sub(r"\d+\.\d+(e-?\d+)?", lambda m: "%.6f" % float(m.group(0)), c)
        if not c:
            continue
        head, _, body = c.partition(":-")
        heads = ";".join(sorted(split_top(head.replace(";", ","))) if ";" in head else [head])
        out.add(heads + (":-" + body if body else ""))
    return out

def learn(cmd, model, ev):
    learned = model[:-3] + (".problog" if "problog" in cmd[0] else ".tablog") + ".out.pl"
    try:
        out = subprocess.run(cmd + ["lfi", model, ev, "-s", "1", "-O", learned],
                             capture_output=True, text=True, timeout=300)
    except subprocess.TimeoutExpired:
        return None, "timeout"
    found = [re.match(r"(\S+) \[(.*?)\] \[(.*)\] (\d+)$", l) for l in out.stdout.splitlines()]
    m = next((x for x in reversed(found) if x), None)
    if not m:
        lines = (out.stdout + out.stderr).strip().splitlines()
        return None, next((l for l in reversed(lines) if "Error" in l or "×" in l),
                          lines[-1] if lines else "?")
    weights = [float(w) for w in split_top(m.group(2))]
    names = split_top(m.group(3))
    by_name = {}
    for n, w in zip(names, weights):
        by_name.setdefault(n.replace(" ", ""), []).append(w)
    program = clauses(learned)
    if os.path.exists(learned):
        os.remove(learned)
    return (by_name, int(m.group(4)), program), None

def main():
    args = sys.argv[1:]
    if "--programs" in args:
        args.remove("--programs")
    defaults = {"--n": "200", "--seed": "0", "--keep": None, "--only": ",".join(FORMS)}
    opt, (problog, tablog) = options(args, defaults)
    forms = opt["--only"].split(",")
    r = random.Random(int(opt["--seed"]))
    work = opt["--keep"] or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    agree = differ = both_fail = problog_fails = 0
    for n in range(int(opt["--n"])):
        model, ev = generate(r, forms)
        mf, ef = os.path.join(work, "p%d.pl" % n), os.path.join(work, "p%d.ev" % n)
        open(mf, "w").write(model)
        open(ef, "w").write(ev)
        theirs, their_err = learn([problog], mf, ef)
        ours, our_err = learn([tablog], mf, ef)
        if their_err and our_err:
            both_fail += 1
            ok = True
        elif their_err and not our_err and re.search(r"InconsistentEvidenceError|KeyError", their_err):
            # ProbLog stops on an impossible example found while grounding (it skips one found
            # while evaluating; tablog skips both kinds), and crashes (KeyError) on some keyed
            # parameters that no example reaches in one of its passes.
            problog_fails += 1
            ok = True
        elif their_err or our_err:
            ok = False
            detail = "problog: %s | tablog: %s" % (their_err, our_err)
        else:
            (tn, ti, tp), (on, oi, op) = theirs, ours
            ok = set(tn) == set(on) and all(
                len(tn[k]) == len(on[k]) and all(abs(a - b) <= 1e-6 for a, b in zip(tn[k], on[k]))
                for k in tn)
            detail = "problog %s (%d it) | tablog %s (%d it)" % (tn, ti, on, oi)
            if ok and "--programs" in sys.argv and tp != op:
                ok = False
                detail = "learned programs: only problog %s | only tablog %s" % (
                    sorted(tp - op), sorted(op - tp))
        if ok:
            agree += 1
            if not opt["--keep"]:
                os.remove(mf)
                os.remove(ef)
        else:
            differ += 1
            print("DIFF %s: %s" % (mf, detail))
    print("%d agree (%d rejected by both, %d where ProbLog stops with an error), "
          "%d differ" % (agree, both_fail, problog_fails, differ))

if __name__ == "__main__":
    main()
