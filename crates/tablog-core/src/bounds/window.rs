//! Window bounds: ground program + one query + the evidence → an interval for `P(q | e)` from
//! the query's nearest ancestors alone, for the acyclic part of a program (a grid-shaped
//! Bayesian network, where the whole program is far too wide to compile).
//!
//! The window `W` holds the atoms within `depth` rule steps of the query (with the choices
//! their rules use); its boundary `B` is the atoms outside `W` that `W`'s rules read. Evidence
//! that depends on `W` (on an atom of it, or on a choice group it draws from) joins it with
//! its own ancestors, and a boundary atom that depends on `W` joins it with its rules, until
//! neither the rest of the evidence nor the boundary depends on `W`. Given `B`, the query and
//! the evidence inside, `e_W`, are then functions of `W`'s own choices only, independent of
//! the evidence outside, so
//! `P(q | e) = Σ_b P(b | e) P(q | e_W, b) ∈ [min_b P(q | e_W, b), max_b P(q | e_W, b)]`.
//!
//! The extremes are bounded on one BDD over `W`'s choices and `B`'s atoms as free variables,
//! evaluated bottom-up with a boundary variable's node taking the larger (upper bound) or the
//! smaller (lower bound) of its children instead of their weighted sum. That lets the
//! boundary's values depend on the variables above it in the order, which can only widen the
//! interval, and keeps the values probabilities; with evidence inside, the ratio is bounded
//! by bisection ([`Window::extremes`]). Far ancestors matter little in a network that forgets
//! (a 30×30 grid's corner moves by 2.5e-6 over its boundary's values at depth 10), so the
//! interval narrows fast as the window grows; the windows are tried at growing depths while
//! the budgets allow, and every one is sound, so they are intersected.

use crate::circuit::bdd::{Bdd, BddNode, BddRef, Limits, FALSE, TERMINAL, TRUE};
use crate::circuit::head_weights;
use crate::ground::ground_program::{GroundProgram, Lit, NodeId, NodeKind};
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;

/// Budgets of one query's windows.
pub struct WindowBudget {
    pub deadline: Option<Instant>,
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Nodes of one window's BDD.
    pub max_nodes: usize,
    /// Stop growing the window once the interval is this narrow.
    pub gap: f64,
}

/// Who reads each node: the nodes with a body that holds it (built once per program).
pub struct Readers(FxHashMap<NodeId, Vec<NodeId>>);

impl Readers {
    pub fn new(gp: &GroundProgram) -> Readers {
        let mut map: FxHashMap<NodeId, Vec<NodeId>> = FxHashMap::default();
        for n in gp.relevant_nodes() {
            for &b in &gp.node(n).bodies {
                for l in gp.bodies[b as usize].iter() {
                    map.entry(l.node()).or_default().push(n);
                }
            }
        }
        Readers(map)
    }

    fn of(&self, n: NodeId) -> &[NodeId] {
        self.0.get(&n).map_or(&[], |v| &v[..])
    }
}

/// The tightest window interval on `P(q | e)` found within the budget, `None` when no
/// window applies (a cycle in it, or a boundary atom that depends on it).
pub fn window_bounds(
    gp: &GroundProgram,
    readers: &Readers,
    query: Lit,
    evidence: &[Lit],
    budget: &WindowBudget,
) -> Option<(f64, f64)> {
    let query = canonical(gp, query);
    let evidence: Vec<Lit> = evidence.iter().map(|&l| canonical(gp, l)).collect();
    let mut best: Option<(f64, f64)> = None;
    let mut last_size = 0;
    for depth in 1.. {
        if budget.deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        // The evidence that depends on the window joins it (with its own ancestors), and so
        // does a boundary atom that depends on it (its rules, one step), until the rest of
        // the evidence and the boundary are independent of the window.
        let mut roots = vec![(query.node(), depth)];
        let (window, inside_evidence) = loop {
            let Some(window) = Window::new(gp, &roots).filter(|w| w.inside.len() <= MAX_WINDOW)
            else {
                return best;
            };
            let reach = window.dependents(gp, readers);
            let before = roots.len();
            roots.extend(
                window
                    .boundary
                    .iter()
                    .filter(|b| reach.contains(b))
                    .map(|&b| (b, 0)),
            );
            let dependent: Vec<Lit> = evidence
                .iter()
                .copied()
                .filter(|l| reach.contains(&l.node()))
                .collect();
            roots.extend(
                dependent
                    .iter()
                    .map(|l| l.node())
                    .filter(|n| !window.inside.contains(n))
                    .map(|n| (n, depth)),
            );
            if roots.len() == before {
                break (window, dependent);
            }
        };
        if window.inside.len() == last_size {
            break;
        }
        last_size = window.inside.len();
        let Some((lo, hi)) = window.extremes(gp, query, &inside_evidence, budget) else {
            break;
        };
        let (lo, hi) = match best {
            Some((a, b)) => (lo.max(a), hi.min(b)),
            None => (lo, hi),
        };
        best = Some((lo, hi.max(lo)));
        if hi - lo <= budget.gap || window.boundary.is_empty() {
            break;
        }
    }
    best
}

/// The literal a target stands for once aliases are followed: a target's node may be the
/// answer of a more general call whose only rule is the atom's own node (`a :- b`), which
/// the atoms of the window read instead.
fn canonical(gp: &GroundProgram, mut l: Lit) -> Lit {
    for _ in 0..64 {
        let node = gp.node(l.node());
        if matches!(node.kind, NodeKind::Choice { .. }) || node.certain {
            break;
        }
        let [b] = node.bodies[..] else { break };
        let [inner] = gp.bodies[b as usize][..] else {
            break;
        };
        if matches!(gp.node(inner.node()).kind, NodeKind::Choice { .. }) {
            break;
        }
        l = if l.is_neg() { inner.negate() } else { inner };
    }
    l
}

/// The atoms within a depth of the query and their boundary.
struct Window {
    /// Derived nodes of the window, and the choices their rules use.
    inside: FxHashSet<NodeId>,
    /// Nodes outside that the window's rules read (never choices).
    boundary: FxHashSet<NodeId>,
}

impl Window {
    /// The window of each root's own number of rule steps around it; `None` when a root is
    /// a choice.
    fn new(gp: &GroundProgram, roots: &[(NodeId, usize)]) -> Option<Window> {
        if roots
            .iter()
            .any(|&(r, _)| matches!(gp.node(r).kind, NodeKind::Choice { .. }))
        {
            return None;
        }
        let deepest = roots.iter().map(|&(_, d)| d).max().unwrap_or(0);
        // Steps left per derived node of the window, taken deepest first.
        let mut left: FxHashMap<NodeId, usize> = FxHashMap::default();
        let mut by_left: Vec<Vec<NodeId>> = vec![Vec::new(); deepest + 1];
        for &(r, d) in roots {
            if left.get(&r).is_none_or(|&l| l < d) {
                left.insert(r, d);
                by_left[d].push(r);
            }
        }
        let mut inside = FxHashSet::default();
        let mut boundary = FxHashSet::default();
        for d in (0..=deepest).rev() {
            for n in std::mem::take(&mut by_left[d]) {
                if left[&n] != d {
                    continue;
                }
                for &b in &gp.node(n).bodies {
                    for l in gp.bodies[b as usize].iter() {
                        let m = l.node();
                        if matches!(gp.node(m).kind, NodeKind::Choice { .. }) {
                            inside.insert(m);
                        } else if d > 0 {
                            if left.get(&m).is_none_or(|&l| l < d - 1) {
                                left.insert(m, d - 1);
                                by_left[d - 1].push(m);
                            }
                        } else {
                            boundary.insert(m);
                        }
                    }
                }
            }
        }
        boundary.retain(|b| !left.contains_key(b));
        inside.extend(left.into_keys());
        Some(Window { inside, boundary })
    }

    /// Every node that depends on the window: its own, the other heads of the choice groups
    /// it draws from, and whatever reads those, transitively.
    fn dependents(&self, gp: &GroundProgram, readers: &Readers) -> FxHashSet<NodeId> {
        let mut seen: FxHashSet<NodeId> = FxHashSet::default();
        let mut stack: Vec<NodeId> = Vec::new();
        for &n in &self.inside {
            stack.push(n);
            if let NodeKind::Choice { group, .. } = gp.node(n).kind {
                stack.extend(gp.groups[group as usize].members.iter().map(|&(_, m)| m));
            }
        }
        while let Some(n) = stack.pop() {
            if seen.insert(n) {
                stack.extend(readers.of(n).iter().copied());
            }
        }
        seen
    }

    /// `[lower, upper]` bounds on `min_b P(q | e_W, b)` and `max_b P(q | e_W, b)`, where
    /// `e_W` is the evidence inside the window. Without it: the query's BDD over the window,
    /// swept once taking the minimum and once the maximum at boundary nodes. With it, the
    /// ratio `A(b) / E(b)` (`A`: q ∧ e_W, `E`: e_W) is at most `t` for every `b` when the
    /// maximising sweep of `(1 − t)·[q ∧ e_W] − t·[¬q ∧ e_W]` is at most 0, and at least `t`
    /// when the minimising one is at least 0; both are monotone in `t`, so bisection finds
    /// the bounds. `None` when a budget ran out, the window has a cycle, or the evidence
    /// inside it is impossible.
    fn extremes(
        &self,
        gp: &GroundProgram,
        query: Lit,
        evidence: &[Lit],
        budget: &WindowBudget,
    ) -> Option<(f64, f64)> {
        let mut limits = Limits::new(budget.deadline, usize::MAX);
        limits.interrupt = budget.interrupt.clone();
        let mut bdd = Bdd::new(budget.max_nodes);
        bdd.limits = Some(&limits);
        let mut build = Build {
            gp,
            window: self,
            bdd,
            node_bdd: FxHashMap::default(),
            weight: Vec::new(),
            free: Vec::new(),
            state: FxHashMap::default(),
            depth: 0,
        };
        let q = build.literal(query)?;
        if evidence.is_empty() {
            let lower = build.sweep(q, f64::min);
            let upper = build.sweep(q, f64::max);
            return Some((lower.clamp(0.0, 1.0), upper.clamp(0.0, 1.0)));
        }
        let mut e = TRUE;
        for &l in evidence {
            let f = build.literal(l)?;
            e = build.bdd.and(e, f).ok()?;
        }
        let nq = build.bdd.not(q).ok()?;
        let with_q = build.bdd.and(q, e).ok()?;
        let without_q = build.bdd.and(nq, e).ok()?;
        let pairs = Pairs::new(&build.bdd.nodes, with_q, without_q, budget.max_nodes)?;
        if pairs.sweep(&build, 1.0, 1.0, f64::max) <= 0.0 {
            return None;
        }
        let score = |t: f64, pick: fn(f64, f64) -> f64| pairs.sweep(&build, 1.0 - t, -t, pick);
        // The smallest t whose maximising sweep is at most 0 (true at t = 1), and the largest
        // t whose minimising sweep is at least 0 (true at t = 0).
        let (mut a, mut b) = (0.0, 1.0);
        for _ in 0..BISECTIONS {
            let t = 0.5 * (a + b);
            if score(t, f64::max) <= 0.0 {
                b = t;
            } else {
                a = t;
            }
        }
        let upper = b;
        let (mut a, mut b) = (0.0, 1.0);
        for _ in 0..BISECTIONS {
            let t = 0.5 * (a + b);
            if score(t, f64::min) >= 0.0 {
                a = t;
            } else {
                b = t;
            }
        }
        Some((a, upper.max(a)))
    }
}

/// The most nodes a window may hold (its BDD's budget usually stops it long before).
const MAX_WINDOW: usize = 1 << 18;

/// Halvings of the interval of a ratio bound: 2^-30 is far below any gap asked for.
const BISECTIONS: usize = 30;

/// The product of two disjoint BDDs `f1` and `f2` as one diagram with three terminals (neither,
/// `f1`, `f2`), children before parents, so that a sweep can give the terminals any values.
struct Pairs {
    /// (level, lo, hi) per entry; entries 0, 1, 2 are the terminals.
    entries: Vec<(u32, u32, u32)>,
    root: u32,
}

impl Pairs {
    fn new(nodes: &[BddNode], f1: BddRef, f2: BddRef, max_entries: usize) -> Option<Pairs> {
        let mut pairs = Pairs {
            entries: vec![(TERMINAL, 0, 0); 3],
            root: 0,
        };
        let mut memo: FxHashMap<(BddRef, BddRef), u32> = FxHashMap::default();
        pairs.root = pairs.pair(nodes, &mut memo, f1, f2, max_entries)?;
        Some(pairs)
    }

    fn pair(
        &mut self,
        nodes: &[BddNode],
        memo: &mut FxHashMap<(BddRef, BddRef), u32>,
        u: BddRef,
        v: BddRef,
        max_entries: usize,
    ) -> Option<u32> {
        match (u, v) {
            (FALSE, FALSE) => return Some(0),
            (TRUE, _) => return Some(1),
            (_, TRUE) => return Some(2),
            _ => {}
        }
        if let Some(&i) = memo.get(&(u, v)) {
            return Some(i);
        }
        if self.entries.len() >= max_entries {
            return None;
        }
        let level = nodes[u as usize].level.min(nodes[v as usize].level);
        let split = |f: BddRef| {
            let n = nodes[f as usize];
            if n.level == level {
                (n.lo, n.hi)
            } else {
                (f, f)
            }
        };
        let ((u0, u1), (v0, v1)) = (split(u), split(v));
        let lo = self.pair(nodes, memo, u0, v0, max_entries)?;
        let hi = self.pair(nodes, memo, u1, v1, max_entries)?;
        let i = self.entries.len() as u32;
        self.entries.push((level, lo, hi));
        memo.insert((u, v), i);
        Some(i)
    }

    /// The root's value with `a` at the `f1` terminal and `b` at the `f2` one, weighted sums
    /// at choice levels and `pick` at boundary levels.
    fn sweep(&self, build: &Build, a: f64, b: f64, pick: fn(f64, f64) -> f64) -> f64 {
        let mut value = vec![0.0; self.entries.len()];
        value[1] = a;
        value[2] = b;
        for (i, &(level, lo, hi)) in self.entries.iter().enumerate().skip(3) {
            value[i] = build.combine(level, value[lo as usize], value[hi as usize], pick);
        }
        value[self.root as usize]
    }
}

/// Where a node stands in the depth-first build.
#[derive(Clone, Copy, PartialEq)]
enum Visit {
    Open,
    Done,
}

struct Build<'a, 'l> {
    gp: &'a GroundProgram,
    window: &'a Window,
    bdd: Bdd<'l>,
    node_bdd: FxHashMap<NodeId, BddRef>,
    /// Per level: the weight of the variable being true (NaN for a boundary variable).
    weight: Vec<f64>,
    /// Per level: whether it is a boundary variable.
    free: Vec<bool>,
    state: FxHashMap<NodeId, Visit>,
    /// How deep the build recurses now (see [`MAX_DEPTH`]).
    depth: usize,
}

/// The deepest the build may recurse: a window whose chains of rules go deeper is left to the
/// search (the stack is the main thread's).
const MAX_DEPTH: usize = 20_000;

impl Build<'_, '_> {
    /// The BDD of node `n`, building what it reads first (levels in first-reached order);
    /// `None` on a cycle or an exhausted budget.
    fn node(&mut self, n: NodeId) -> Option<BddRef> {
        if let Some(&f) = self.node_bdd.get(&n) {
            return Some(f);
        }
        if self.window.boundary.contains(&n) {
            let level = self.new_level(f64::NAN, true);
            let v = self.bdd.var(level).ok()?;
            self.node_bdd.insert(n, v);
            return Some(v);
        }
        let gp = self.gp;
        if let NodeKind::Choice { group, .. } = gp.node(n).kind {
            self.choices(group)?;
            return self.node_bdd.get(&n).copied();
        }
        match self.state.insert(n, Visit::Open) {
            Some(Visit::Open) => return None,
            Some(Visit::Done) | None => {}
        }
        if self.depth >= MAX_DEPTH {
            return None;
        }
        self.depth += 1;
        let f = self.disjunction(n);
        self.depth -= 1;
        let f = f?;
        self.state.insert(n, Visit::Done);
        self.node_bdd.insert(n, f);
        Some(f)
    }

    /// The OR of `n`'s bodies.
    fn disjunction(&mut self, n: NodeId) -> Option<BddRef> {
        let gp = self.gp;
        let mut f = FALSE;
        for &b in &gp.node(n).bodies {
            let mut conj = TRUE;
            for &l in gp.bodies[b as usize].iter() {
                let g = self.node(l.node())?;
                let g = if l.is_neg() { self.bdd.not(g).ok()? } else { g };
                conj = self.bdd.and(conj, g).ok()?;
                if conj == FALSE {
                    break;
                }
            }
            f = self.bdd.or(f, conj).ok()?;
            if f == TRUE {
                break;
            }
        }
        Some(f)
    }

    /// The BDD of a literal.
    fn literal(&mut self, l: Lit) -> Option<BddRef> {
        let f = self.node(l.node())?;
        if l.is_neg() {
            self.bdd.not(f).ok()
        } else {
            Some(f)
        }
    }

    /// The variables of choice group `group`, heads on consecutive levels: head j is
    /// `¬b1 ∧ … ∧ ¬b(j-1) ∧ bj` with weight `pj / (1 − p1 − … − p(j-1))`, as the compiler
    /// writes them.
    fn choices(&mut self, group: u32) -> Option<()> {
        let mut none_before = TRUE;
        for (m, w) in head_weights(self.gp, group) {
            if w.is_nan() {
                // A decision or an unset parameter: no probability to bound with.
                return None;
            }
            let level = self.new_level(w, false);
            let v = self.bdd.var(level).ok()?;
            let f = self.bdd.and(none_before, v).ok()?;
            self.node_bdd.insert(m, f);
            let nv = self.bdd.not(v).ok()?;
            none_before = self.bdd.and(none_before, nv).ok()?;
        }
        Some(())
    }

    fn new_level(&mut self, weight: f64, free: bool) -> u32 {
        self.weight.push(weight);
        self.free.push(free);
        (self.weight.len() - 1) as u32
    }

    /// The value of `root` where each choice variable counts by its weight and each boundary
    /// variable takes `pick` of its two children. Node indices grow from the terminals up, so
    /// one pass in index order sees the children first.
    fn sweep(&self, root: BddRef, pick: fn(f64, f64) -> f64) -> f64 {
        let nodes = &self.bdd.nodes;
        let mut value = vec![0.0; root as usize + 2];
        value[TRUE as usize] = 1.0;
        for i in 2..=root as usize {
            let node = nodes[i];
            value[i] = self.combine(
                node.level,
                value[node.lo as usize],
                value[node.hi as usize],
                pick,
            );
        }
        value[root as usize]
    }

    /// A node's value from its children's: `pick` at a boundary level, the variable's
    /// weighted sum at a choice level (both sweeps use this rule).
    fn combine(&self, level: u32, lo: f64, hi: f64, pick: fn(f64, f64) -> f64) -> f64 {
        let level = level as usize;
        if self.free[level] {
            pick(lo, hi)
        } else {
            let w = self.weight[level];
            w * hi + (1.0 - w) * lo
        }
    }
}
