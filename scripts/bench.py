#!/usr/bin/env python3
"""The benchmark suite of issue 9: generated programs -> timed tablog runs -> a Markdown table.

usage: scripts/bench.py [--family F ...] [--sizes N ... | --sizes F=N,N ...] [--timeout S]
                        [--repeat K] [--family-budget S] [--problog PATH] [--out FILE] [--smoke]

Input: the deterministic generator `../shared/bench/gen.py` (beside the repository; `--gen PATH`
or $TABLOG_BENCH_GEN override it), ProbLog 2.3's reference times `../shared/bench/baseline.md`
(optional) and the release binary `target/release/tablog` (`--tablog PATH`; build it first with
`cargo build --release`).
Output: one Markdown table per family (size, wall time, peak RSS, circuit nodes, the result, and
ProbLog's time beside it) on stdout and in `--out` (default target/bench/results.md); the
programs go to target/bench/programs. Exit status 1 if a run failed, 0 otherwise.

For every family the sizes run in increasing order, and the family stops at its first timeout
(or when its runs have used `--family-budget` seconds). Each run is the whole process: wall time
from spawn to exit; peak RSS of the child from wait4,
or from /proc's VmHWM for a child smaller than this script (wait4 charges the forked Python image
to the child). A run shorter than 10 s is repeated `--repeat` times and the median is kept. The circuit size comes from the
`% circuit: N nodes` lines that `-v` prints to stderr (the largest, if several).
Commands: `tablog -v FILE`, `tablog dt -v FILE` (viral), `tablog lfi -v MODEL EV -n 50` (lfi).
A family whose subcommand does not exist yet (clap's usage-error exit status 2) is skipped.

`--smoke` is the CI mode: every family once at its smallest size with a short timeout, checking
only that each run succeeds (never a timed assertion). `--problog PATH` also runs the reference
ProbLog live on every program (same timeout, `-k sdd` unless `--problog-k`), and reports the
ratio and the largest difference between the answers.
"""
import argparse
import importlib.util
import os
import re
import resource
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(REPO, "..", "shared", "bench")
FAMILIES = ["reach", "smokers", "bn", "bnad", "coins", "viral", "closure", "afford", "lfi"]
LFI_ITERATIONS = "50"
REPEAT_BELOW_S = 10.0   # runs at least this long are measured once
USAGE_ERROR = 2         # clap's exit status for an unknown subcommand or flag


# ---------------------------------------------------------------- running one process

class Run:
    """One finished (or killed) process: status is ok, error, timeout or skipped."""

    def __init__(self, status, wall, rss_kib, stdout="", stderr=""):
        self.status, self.wall, self.rss_kib = status, wall, rss_kib
        self.stdout, self.stderr = stdout, stderr


def run_process(cmd, timeout):
    """Run cmd in its own process group; kill the group after `timeout` seconds."""
    forked_from = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    out = {}

    def drain(name, pipe):
        out[name] = pipe.read().decode(errors="replace")

    readers = [threading.Thread(target=drain, args=(n, p))
               for n, p in (("stdout", proc.stdout), ("stderr", proc.stderr))]
    for r in readers:
        r.start()
    # A thread blocks in wait4, so the end time is exact; this thread polls memory meanwhile.
    reaped = {}

    def reap():
        reaped["result"] = os.wait4(proc.pid, 0)
        reaped["end"] = time.perf_counter()

    reaper = threading.Thread(target=reap)
    reaper.start()
    killed, polled = False, 0
    while reaper.is_alive():
        polled = max(polled, high_water_kib(proc.pid))
        if time.perf_counter() - start > timeout:
            os.killpg(proc.pid, signal.SIGKILL)
            killed = True
            break
        # Poll every ms at first (short runs), then back off to 20 ms to leave the CPU alone.
        reaper.join(min(0.02, 0.001 + (time.perf_counter() - start) / 50))
    reaper.join()
    _, status, usage = reaped["result"]
    wall = reaped["end"] - start
    for r in readers:
        r.join()
    proc.returncode = os.waitstatus_to_exitcode(status)
    if killed:
        state = "timeout"
    elif proc.returncode == 0:
        state = "ok"
    else:
        state = "error"
    # The child's ru_maxrss also counts the Python image it was forked from: it is the child's
    # own peak only when larger than that; otherwise the polled VmHWM is (a lower bound).
    # A child that exits before the first poll gets that image's size as an upper bound.
    rss = usage.ru_maxrss if usage.ru_maxrss > forked_from else polled
    run = Run(state, wall, rss or forked_from, out.get("stdout", ""), out.get("stderr", ""))
    run.rss_upper = rss == 0
    run.returncode = proc.returncode
    return run


def high_water_kib(pid):
    """VmHWM of a live process from /proc (0 once it has exited, or off Linux)."""
    try:
        with open("/proc/%d/status" % pid) as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def measure(cmd, timeout, repeat):
    """Median of up to `repeat` runs (runs of REPEAT_BELOW_S or longer are not repeated)."""
    runs = []
    while True:
        run = run_process(cmd, timeout)
        runs.append(run)
        if run.status != "ok" or run.wall >= REPEAT_BELOW_S or len(runs) >= repeat:
            break
    if runs[-1].status != "ok":
        return runs[-1]
    runs.sort(key=lambda r: r.wall)
    mid = runs[(len(runs) - 1) // 2]
    mid.wall = statistics.median(r.wall for r in runs)
    exact = [r.rss_kib for r in runs if not r.rss_upper]
    mid.rss_kib = int(statistics.median(exact)) if exact else mid.rss_kib
    mid.rss_upper = not exact
    mid.n = len(runs)
    return mid


# ---------------------------------------------------------------- programs and commands

def load_generator(path):
    if not os.path.isfile(path):
        sys.exit("bench.py: the program generator is missing: %s\n"
                 "  It lives in the shared folder beside the repository (../shared/bench/gen.py);\n"
                 "  pass --gen PATH or set TABLOG_BENCH_GEN." % os.path.normpath(path))
    spec = importlib.util.spec_from_file_location("tablog_bench_gen", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def generate(gen_path, outdir, family, sizes):
    """Write outdir/<family>_<size>.pl (and .ev for lfi) by running gen.py itself."""
    cmd = [sys.executable, gen_path, outdir, "--family", family, "--sizes"] + [str(s) for s in sizes]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def program(outdir, family, size):
    base = os.path.join(outdir, "%s_%d" % (family, size))
    return base + ".pl", base + ".ev"


def tablog_cmd(binary, family, pl, ev):
    if family == "viral":
        return [binary, "dt", "-v", pl]
    if family == "lfi":
        return [binary, "lfi", "-v", pl, ev, "-n", LFI_ITERATIONS]
    return [binary, "-v", pl]


def problog_cmd(binary, family, pl, ev, k):
    if family == "viral":
        return [binary, "dt", pl, "-k", k]
    if family == "lfi":
        return [binary, "lfi", pl, ev, "-n", LFI_ITERATIONS, "-k", k]
    return [binary, pl, "-k", k]


def circuit_nodes(stderr):
    sizes = [int(n) for n in re.findall(r"^% circuit: (\d+) nodes", stderr, re.M)]
    return max(sizes) if sizes else None


def evaluation_speed(stderr):
    """(edges, edges per second) from the `% evaluated: N edges, R edges/s` line of `-v`."""
    m = re.search(r"^% evaluated: (\d+) edges, ([0-9.eE+-]+) edges/s", stderr, re.M)
    return (int(m.group(1)), float(m.group(2))) if m else None


def speed_line(sections_rows):
    """The evaluation speed on the largest circuit of the run (prob runs only: `dt` and `lfi`
    evaluate differently)."""
    best = None
    for family, rows in sections_rows:
        for row in rows:
            run = row.get("tablog")
            if run is None or run.status != "ok":
                continue
            nodes, speed = circuit_nodes(run.stderr), evaluation_speed(run.stderr)
            if nodes is not None and speed is not None and (best is None or nodes > best[2]):
                best = (family, row["size"], nodes, speed)
    if best is None:
        return ""
    family, size, nodes, (edges, rate) = best
    return ("Evaluation speed on the largest circuit of this run: %s_%d, %d nodes, %d edges "
            "evaluated, %.3g edges/s (from `-v`; the last of the repeated runs)." % (family, size, nodes, edges, rate))


def answers(stdout):
    """`name:<TAB>value` lines (queries; decisions and SCORE for dt) as a dict of floats."""
    vals = {}
    for line in stdout.splitlines():
        m = re.match(r"^\s*(.+?):\s+(-?[0-9.]+(?:[eE][-+]?\d+)?)\s*$", line)
        if m:
            vals[m.group(1)] = float(m.group(2))
    return vals


def result_text(family, stdout):
    """What the table shows of the answer: SCORE for dt, otherwise the first two lines."""
    lines = [l.strip() for l in stdout.splitlines() if l.strip()]
    if family == "viral":
        score = [l for l in lines if l.startswith("SCORE")]
        return score[0] if score else ""
    more = " (+%d)" % (len(lines) - 2) if len(lines) > 2 else ""
    text = "; ".join(re.sub(r"\s+", " ", l) for l in lines[:2]) + more
    return text if len(text) <= 70 else text[:67] + "..."


def max_difference(a, b):
    common = set(a) & set(b)
    if not common:
        return None
    return max(abs(a[k] - b[k]) for k in common)


# ---------------------------------------------------------------- ProbLog's baseline.md

def parse_baseline(path):
    """{family: {size: {backend: (wall_s or None for timeout, rss_mib)}}} from baseline.md.

    Reads the per-family tables (`## reach` followed by `| size | sdd wall s | sdd RSS MiB |`
    ...) and the prose bullets of the mission families (`afford`, `lfi`)."""
    if not os.path.isfile(path):
        return {}
    text = open(path, encoding="utf-8").read()
    table = {}
    family, columns = None, None
    for line in text.splitlines():
        head = re.match(r"^## (\w+)\s*$", line)
        if head:
            family, columns = head.group(1), None
            continue
        if family is None or not line.startswith("|"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[0] == "size":
            columns = cells
            continue
        if columns is None or not cells[0].isdigit():
            continue
        row = dict(zip(columns, cells))
        for col, val in row.items():
            m = re.match(r"^(\w+) wall s$", col)
            if not m or not val or val == "error":
                continue
            k = m.group(1)
            wall = None if val.startswith(">") else float(val.split()[0])
            rss = re.sub(r"[^0-9.]", "", row.get("%s RSS MiB" % k, ""))
            table.setdefault(family, {}).setdefault(int(cells[0]), {})[k] = \
                (wall, float(rss) if rss else None)
    for fam in ("afford", "lfi"):
        bullet = re.search(r"^\* `%s`(.*?)(?=^\* |^#|\Z)" % fam, text, re.M | re.S)
        if not bullet:
            continue
        body = bullet.group(1).replace("\n", " ")
        body = body[body.find("problog"):]
        for size, wall in re.findall(r"(\d[\d,]*)(?: objects| examples|:) ?([\d.]+) s", body):
            table.setdefault(fam, {})[int(size.replace(",", ""))] = {"sdd": (float(wall), None)}
        for size in re.findall(r"(\d+): timeout", body):
            table.setdefault(fam, {})[int(size)] = {"sdd": (None, None)}
    return table


def best_baseline(family_table, size):
    """The faster finished backend at one size: (backend, wall, rss); wall None = timeout.

    A size that baseline.md lacks counts as a timeout when every backend timed out already at
    a smaller size (each backend's sizes stop at its first timeout)."""
    entry = family_table.get(size)
    if not entry:
        first_timeouts = {}
        for s in sorted(family_table):
            for k, (w, _) in family_table[s].items():
                if w is None:
                    first_timeouts.setdefault(k, s)
        backends = {k for e in family_table.values() for k in e}
        if backends and all(first_timeouts.get(k, size + 1) < size for k in backends):
            return ("all", None, None)
        return None
    done = [(w, k, r) for k, (w, r) in entry.items() if w is not None]
    if not done:
        return ("all", None, None)
    w, _, k, r = min((w, k != "sdd", k, r) for w, k, r in done)   # sdd wins a tie
    return (k, w, r)


# ---------------------------------------------------------------- the suite

def run_family(args, family, sizes, baseline, log):
    """Rows of one family: dicts with size, tablog run, live ProbLog run and the baseline."""
    rows = []
    generate(args.gen, args.workdir, family, sizes)
    spent, problog_done = 0.0, args.problog is None
    for size in sizes:
        if args.family_budget and spent > args.family_budget:
            rows.append({"size": size, "note": "family budget of %d s used" % args.family_budget})
            break
        pl, ev = program(args.workdir, family, size)
        run = measure(tablog_cmd(args.tablog, family, pl, ev), args.timeout, args.repeat)
        spent += run.wall * getattr(run, "n", 1)
        if run.status == "error" and run.returncode == USAGE_ERROR:
            first = (run.stderr.strip().splitlines() or [""])[0]
            log("%-8s skipped: tablog has no `%s` command yet (%s)" % (family, family, first))
            return [{"size": size, "note": "skipped: `tablog %s` not available (exit 2)" % family}]
        row = {"size": size, "tablog": run, "baseline": best_baseline(baseline.get(family, {}), size)}
        if not problog_done:
            row["problog"] = measure(problog_cmd(args.problog, family, pl, ev, args.problog_k),
                                     args.timeout, args.repeat)
            problog_done = row["problog"].status == "timeout"
        rows.append(row)
        log(progress_line(family, row))
        if run.status == "timeout":
            break
    return rows


def progress_line(family, row):
    run = row["tablog"]
    text = "%-8s %5d  %-7s %8.3f s %8.1f MiB" % (family, row["size"], run.status, run.wall,
                                                  run.rss_kib / 1024)
    if "problog" in row:
        text += "   problog %-7s %8.3f s" % (row["problog"].status, row["problog"].wall)
    return text


def fmt_time(run, timeout):
    if run is None:
        return ""
    if run.status == "timeout":
        return "> %g" % timeout
    if run.status != "ok":
        return "error"
    return "%.3f" % run.wall if run.wall < 10 else "%.1f" % run.wall


def fmt_mib(run):
    return ("≤ %.0f" if run.rss_upper else "%.0f") % (run.rss_kib / 1024)


def fmt_ratio(slow, fast):
    if slow is None or fast is None or fast <= 0:
        return ""
    r = slow / fast
    return "%.0f×" % r if r >= 10 else ("%.1f×" % r if r >= 0.1 else "%.2f×" % r)


def table(family, rows, args):
    live = args.problog is not None
    head = ["size", "tablog s", "tablog MiB", "circuit nodes", "result",
            "ProbLog s (baseline)", "ProbLog MiB", "speed-up"]
    if live:
        head += ["ProbLog live s", "live MiB", "live speed-up", "max answer diff"]
    lines = ["### %s" % family, "", "| " + " | ".join(head) + " |",
             "|" + "---:|" * 4 + "---|" + "---:|" * (len(head) - 5)]
    for row in rows:
        if "note" in row:
            lines.append("| %d | %s |" % (row["size"], row["note"]) + " |" * (len(head) - 2))
            continue
        run = row["tablog"]
        ok = run.status == "ok"
        nodes = circuit_nodes(run.stderr) if ok else None
        err = "" if ok or run.status == "timeout" else \
            (run.stderr.strip().splitlines() or ["exit %d" % run.returncode])[-1][:60]
        cells = [str(row["size"]), fmt_time(run, args.timeout),
                 fmt_mib(run) if ok else ("≥ %.0f" % (run.rss_kib / 1024) if run.status == "timeout" else ""),
                 "" if nodes is None else str(nodes),
                 result_text(family, run.stdout) if ok else err.replace("|", "\\|")]
        best = row["baseline"]
        if best is None:
            cells += ["", "", ""]
        elif best[1] is None:
            cells += ["> 60", "", "> " + fmt_ratio(60, run.wall) if ok else ""]
        else:
            k, wall, rss = best
            cells += ["%g%s" % (wall, "" if k == "sdd" else " (%s)" % k),
                      "" if rss is None else "%g" % rss, fmt_ratio(wall, run.wall if ok else None)]
        if live:
            ref = row.get("problog")
            cells.append(fmt_time(ref, args.timeout))
            if ref is not None and ref.status == "ok":
                diff = max_difference(answers(run.stdout), answers(ref.stdout)) if ok else None
                cells += [fmt_mib(ref), fmt_ratio(ref.wall, run.wall if ok else None),
                          "" if diff is None else "%.1e" % diff]
            else:
                cells += ["", "", ""]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def parse_sizes(specs, families, defaults):
    """`--sizes 10 20` for every family, `--sizes reach=30,40 bn=9` per family."""
    sizes = {f: list(defaults[f]) for f in families}
    plain = [s for s in specs or [] if "=" not in s]
    if plain:
        sizes = {f: [int(s) for s in plain] for f in families}
    for spec in specs or []:
        if "=" in spec:
            fam, _, vals = spec.partition("=")
            if fam not in FAMILIES:
                sys.exit("bench.py: unknown family in --sizes: %s" % fam)
            sizes[fam] = [int(v) for v in vals.split(",") if v]
    return {f: sorted(set(v)) for f, v in sizes.items() if f in families}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--family", nargs="+", default=FAMILIES, choices=FAMILIES)
    ap.add_argument("--sizes", nargs="+", help="N ... for all families, or FAMILY=N,N,...")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per run (default 60)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per point under 10 s; median (default 3)")
    ap.add_argument("--family-budget", type=float, default=0,
                    help="stop a family once its runs took this many seconds (default: no limit)")
    ap.add_argument("--problog", help="also run this reference ProbLog executable live")
    ap.add_argument("--problog-k", default="sdd", help="ProbLog's compiler for --problog (default sdd)")
    ap.add_argument("--tablog", default=os.path.join(REPO, "target", "release", "tablog"))
    ap.add_argument("--gen", default=os.environ.get("TABLOG_BENCH_GEN", os.path.join(SHARED, "gen.py")))
    ap.add_argument("--baseline", default=os.path.join(SHARED, "baseline.md"))
    ap.add_argument("--workdir", default=os.path.join(REPO, "target", "bench", "programs"))
    ap.add_argument("--out", help="Markdown output (default target/bench/results.md; none with --smoke)")
    ap.add_argument("--smoke", action="store_true",
                    help="CI: each family once at its smallest size, 20 s timeout, success only")
    args = ap.parse_args()

    gen = load_generator(args.gen)
    if not os.access(args.tablog, os.X_OK):
        sys.exit("bench.py: no tablog binary at %s; run `cargo build --release` first" % args.tablog)
    sizes = parse_sizes(args.sizes, args.family, gen.DEFAULT_SIZES)
    tmp = None
    if args.smoke:
        sizes = {f: v[:1] for f, v in sizes.items()}
        args.timeout, args.repeat, args.problog = min(args.timeout, 20.0), 1, None
        tmp = args.workdir = tempfile.mkdtemp(prefix="tablog-bench-")
    elif args.out is None:
        args.out = os.path.join(REPO, "target", "bench", "results.md")
    os.makedirs(args.workdir, exist_ok=True)
    baseline = parse_baseline(args.baseline)
    if not baseline and not args.smoke:
        print("bench.py: no ProbLog baseline at %s; its columns stay empty" % args.baseline, file=sys.stderr)

    log = lambda text: print(text, file=sys.stderr, flush=True)
    started = time.time()
    sections, failed, all_rows = [], [], []
    try:
        for family in args.family:
            rows = run_family(args, family, sizes[family], baseline, log)
            sections.append(table(family, rows, args))
            all_rows.append((family, rows))
            failed += ["%s_%d" % (family, r["size"]) for r in rows
                       if "tablog" in r and r["tablog"].status == "error"]
            if args.smoke:
                failed += ["%s_%d (timeout)" % (family, r["size"]) for r in rows
                           if "tablog" in r and r["tablog"].status == "timeout"]
    finally:
        if tmp:
            shutil.rmtree(tmp, ignore_errors=True)
    header = ("Generated %s; %s; timeout %g s, median of up to %d runs under %g s, total %.0f s."
              % (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime(started)),
                 "command: scripts/bench.py " + " ".join(sys.argv[1:]),
                 args.timeout, args.repeat, REPEAT_BELOW_S, time.time() - started))
    speed = speed_line(all_rows)
    report = header + "\n\n" + "\n\n".join(sections) + "\n" + ("\n" + speed + "\n" if speed else "")
    print(report)
    if args.out:
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        with open(args.out, "w", encoding="utf-8") as f:
            f.write(report)
        log("wrote %s" % args.out)
    if failed:
        log("bench.py: failed runs: %s" % ", ".join(failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
