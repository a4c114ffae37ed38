"""Developer experiment (not part of tablog): an exact frontier dynamic programme for the
`afford` benchmark family of ../shared/bench/gen.py, to measure how many states a
reachability DP needs where tablog's BDD elimination hits its wall (docs/benchmarks.md,
"The afford wall").

The cyclic `hits/2` component is directed reachability on its line graph: one node per
possible hits(X,A), one arc (X,A) -> (A,B) per ground clause instance, i.e. per coin
(X,A,B); a source arc per hits(o1,A) given the action. For each action the arcs are swept
in the order of their middle object (a breadth-first double sweep of the object graph); a
state is the set of frontier nodes reached from the source plus the transitive reachability
relation among the unreached ones, and the targets (moved(O) of the query and evidence)
stay in the frontier to the end.

    python3 scripts/experiments/afford_frontier.py /tmp/b/afford_8.pl [--trace]

prints the four answers (to compare with `tablog prob`) and, on stderr, the largest number
of live states per action (with --trace, per arc)."""
import re, sys, time
from collections import defaultdict, deque

src = open(sys.argv[1]).read()
TRACE = "--trace" in sys.argv[2:]
objs = re.findall(r"^obj\((\w+)\)\.", src, re.M)
shape = dict(re.findall(r"^shape\((\w+),(\w+)\)\.", src, re.M))
rel = {}
for a, b, d in re.findall(r"relDist\((\w+),(\w+),(\d)\)", src):
    rel[(a, b)] = int(d)
acts = ["tap", "push", "grasp"]
disp = {}
for m in re.finditer(r"^(.*dispMag\(o1,1\).*):- handMotion\(o1,(\w+)\)\.", src, re.M):
    ps = [float(x) for x in re.findall(r"([\d.]+)::dispMag", m.group(1))]
    disp[m.group(2)] = ps
src_p = {}
for p, act, d in re.findall(r"^([\d.]+)::hits\(o1,O\) :- handMotion\(o1,(\w+)\), relDist\(o1,O,(\d)\)", src, re.M):
    src_p[(act, int(d))] = float(p)
ev_moved = re.findall(r"evidence\(moved\((\w+)\), (\w+)\)", src)
ev_contact = re.findall(r"evidence\(contact\(o1,(\w+)\), false\)", src)
qobj = re.findall(r"query\(moved\((\w+)\)\)", src)[0]

# line nodes
lines = []
for (a, b), d in rel.items():
    if a == "o1" or d <= 2:
        lines.append((a, b))
idx = {e: i for i, e in enumerate(lines)}
arcs = []  # (u, v, p)
for (x, a) in lines:
    if a == "o1":
        continue
    for (a2, b), d in rel.items():
        if a2 == a and d <= 2:
            arcs.append((idx[(x, a)], idx[(a, b)], 0.5 if d == 1 else 0.2))
# targets: moved(o) pseudo nodes
targets = [qobj, "o1"] + [o for o, _ in ev_moved]
targets = list(dict.fromkeys(targets))
T0 = len(lines)
tid = {o: T0 + i for i, o in enumerate(targets)}
for (x, a) in lines:
    if a in tid:
        arcs.append((idx[(x, a)], tid[a], 1.0))
S = T0 + len(targets)
N = S + 1

# vertex order: BFS from a peripheral object (double sweep)
adj = defaultdict(set)
for (a, b), d in rel.items():
    if d <= 2:
        adj[a].add(b)
def bfs(s):
    dist = {s: 0}
    q = deque([s])
    while q:
        u = q.popleft()
        for w in sorted(adj[u]):
            if w not in dist:
                dist[w] = dist[u] + 1
                q.append(w)
    return dist
d0 = bfs("o1")
far = max(d0, key=lambda o: d0[o])
d1 = bfs(far)
far2 = max(d1, key=lambda o: d1[o])
d2 = bfs(far2)
vorder = sorted(objs, key=lambda o: (d2.get(o, 99), o))
vpos = {o: i for i, o in enumerate(vorder)}
# arc order: by middle vertex position
arcs = [(u, v, p, 1 - p) for (u, v, p) in arcs]
def arcs_for(act):
    src = []
    for (x, a) in lines:
        if x != "o1":
            continue
        p = src_p[(act, rel[("o1", a)])]
        if a in ev_contact:
            src.append((S, idx[(x, a)], 0.0, 1 - p))
        else:
            src.append((S, idx[(x, a)], p, 1 - p))
    def key(arc):
        u, v, pt, pf = arc
        if u == S:
            return vpos.get(lines[v][1], 0) - 0.5
        return vpos.get(lines[u][1], 0)
    return sorted(src + arcs, key=key)

def live_bits(m, last, k):
    """The bits of mask m that are targets or nodes still in the frontier after arc k."""
    out = 0
    while m:
        b = m & -m
        bi = b.bit_length() - 1
        if bi >= T0 or last[bi] > k:
            out |= b
        m ^= b
    return out

def run(act):
    arcs = arcs_for(act)
    # source arcs processed first: each (o1,A) reached with its prob, unless evidence forbids
    # state: (reached_mask, rel tuple) ; rel: dict node -> mask of nodes reachable (frontier only)
    # first/last arc index of each node
    last = [-1] * N
    first = [10**9] * N
    for k, (u, v, p, pf) in enumerate(arcs):
        for w in (u, v):
            last[w] = max(last[w], k)
            first[w] = min(first[w], k)
    for t in tid.values():
        last[t] = 10**9
    last[S] = 10**9
    # initial: source nodes reached probabilistically; their reach bit is fixed up front
    states = {(1 << S, ()): 1.0}
    maxst = 0
    for k, (u, v, p, pf) in enumerate(arcs):
        new = defaultdict(float)
        for (r, rl), w in states.items():
            if pf > 0:
                key = (r, rl)
                new[key] += w * pf
            if p == 0:
                continue
            # arc present
            rd = dict(rl)
            if (r >> u) & 1:
                # v and all v reaches become reached
                add = (1 << v) | rd.get(v, 0)
                r2 = r | add
            else:
                r2 = r
                if not (r >> v) & 1:
                    reach_v = (1 << v) | rd.get(v, 0)
                    # every w that reaches u (and u) now reaches reach_v
                    rd[u] = rd.get(u, 0) | reach_v
                    for z in list(rd):
                        if z != u and (rd[z] >> u) & 1:
                            rd[z] |= reach_v
            # normalize: drop rows of reached nodes, drop reached from masks, drop dead nodes
            rn = {}
            for z, m in rd.items():
                if (r2 >> z) & 1:
                    continue
                if last[z] <= k and z < T0:
                    continue  # z left frontier; its outgoing arcs are all processed
                mm = live_bits(m & ~r2, last, k)
                if mm:
                    rn[z] = mm
            # reached bits: only keep frontier + targets
            key = (r2, tuple(sorted(rn.items())))
            new[key] += w * p
        # normalize the no-arc branch too (drop departed nodes)
        states = defaultdict(float)
        for (r, rl), w in new.items():
            rn = tuple((z, m) for z, m in rl if last[z] > k or z >= T0)
            states[(live_bits(r, last, k), rn)] += w
        maxst = max(maxst, len(states))
        if act == "tap" and TRACE:
            fr = [z for z in range(N) if last[z] > k and any(a[0] == z or a[1] == z for a in arcs[:k+1])]
            print(k, len(states), "frontier", len(fr), file=sys.stderr)
    return states, maxst

t0 = time.time()
tot_e = 0.0
tot_qe = 0.0
per_act = {}
for act in acts:
    states, maxst = run(act)
    pe = 0.0
    pqe = 0.0
    for (r, rl), w in states.items():
        ok = True
        for o, val in ev_moved:
            if bool((r >> tid[o]) & 1) != (val == "true"):
                ok = False
        if not ok:
            continue
        m1 = (r >> tid["o1"]) & 1
        d3 = disp[act][2]
        pd = d3 + (1 - d3) * (0.3 if (m1 and shape["o1"] == "cube") else 0.0)
        pe += w * pd
        if (r >> tid[qobj]) & 1:
            pqe += w * pd
    per_act[act] = pe / 3
    tot_e += pe / 3
    tot_qe += pqe / 3
    print(act, "max states", maxst, file=sys.stderr)
print("time", time.time() - t0, "lines", len(lines), "arcs", len(arcs), file=sys.stderr)
for act in acts:
    print("handMotion(o1,%s): %.8g" % (act, per_act[act] / tot_e))
print("moved(%s): %.8g" % (qobj, tot_qe / tot_e))
