//! Interval evaluation: the cone of a query and its evidence + a partial assignment of the
//! choice groups → for every node of the cone, a lower and an upper bound on its probability
//! given the assignment.
//!
//! The unassigned groups keep their prior (the groups are independent), so an unassigned
//! choice node's bounds are its exact probability. A derived node combines its children by
//! rules that hold whatever the dependence between them:
//! - children are split into classes by the choice groups below them (computed once, on the
//!   whole cone): different classes share no group, so they are independent and combine
//!   exactly (an AND by products, an OR by `1 − Π(1 − ·)`);
//! - within a class, an AND of `k` literals lies in `[max(0, ΣL − (k − 1)), min U]`
//!   (Fréchet), an OR of bodies in `[max L, min(1, ΣU)]`, or in `[ΣL, min(1, ΣU)]` where
//!   the bodies exclude each other (a literal in one, its negation in the other, or two
//!   heads of one annotated disjunction: a Bayesian network's rows);
//! - where a node's whole cone is negation-free over Boolean choices (facts, one-head groups),
//!   every event in it is increasing, so by the Harris–FKG inequality an AND is at least the
//!   product of its literals' lower bounds and an OR at most `1 − Π(1 − U)`.
//!
//! A positive cycle starts from 0 or 1 (whether some derivation may still hold) and improves
//! both bounds by iterating: the union bound `Σ_b min U` downwards (an iterate from bounds
//! above the probabilities stays above) and Fréchet's lower bound upwards (an iterate from
//! below stays below), a bounded number of rounds.

use crate::ground::ground_program::{GroundProgram, Lit, NodeId, NodeKind};

/// A group's value in a partial assignment that has none yet; an assigned group holds one of
/// its outcomes (a head index, or `ground_program::NO_HEAD`).
pub const UNASSIGNED: u32 = u32::MAX - 1;

/// The part of a ground program one query's bounds depend on, with the static facts the
/// interval rules use.
pub struct Cone {
    /// Derived nodes' components, dependencies first, with whether each is a cycle.
    pub components: Vec<(Vec<NodeId>, bool)>,
    /// The choice groups the cone reaches, in ascending order.
    pub groups: Vec<u32>,
    /// Per body: each literal's class, the literals of one class sharing choice groups and
    /// different classes none (empty: a single class).
    literal_classes: Vec<Box<[u8]>>,
    /// Per node: each body's class, as for literals.
    body_classes: Vec<Box<[u8]>>,
    /// Per node: per class of bodies, whether they exclude each other (two bodies hold a
    /// literal and its negation, or two heads of one annotated disjunction).
    exclusive: Vec<Box<[bool]>>,
    /// Per node: its cone is negation-free over Boolean choices.
    monotone: Vec<bool>,
    /// The classes of the roots, as for literals.
    pub root_classes: Box<[u8]>,
}

/// Bitsets over the cone's groups: the groups below each node.
type Support = Option<Box<[u64]>>;

impl Cone {
    /// The cone of `roots` (the query's and the evidence's literals).
    pub fn new(gp: &GroundProgram, roots: &[Lit], all_components: &[Vec<NodeId>]) -> Cone {
        let n = gp.nodes.len();
        let (inside, groups) = gp.cone(roots.iter().map(|l| l.node()));
        let components: Vec<(Vec<NodeId>, bool)> = all_components
            .iter()
            .filter(|c| inside[c[0].0 as usize])
            .map(|c| (c.clone(), gp.is_cyclic(c)))
            .collect();
        let mut cone = Cone {
            components,
            groups,
            literal_classes: vec![Box::default(); gp.bodies.len()],
            body_classes: vec![Box::default(); n],
            exclusive: vec![Box::default(); n],
            monotone: vec![false; n],
            root_classes: Box::default(),
        };
        cone.find_monotone(gp, &inside);
        let supports = cone.find_classes(gp, &inside);
        let of_roots: Vec<&Support> = roots
            .iter()
            .map(|l| &supports[l.node().0 as usize])
            .collect();
        cone.root_classes = classes(&of_roots);
        cone
    }

    fn find_monotone(&mut self, gp: &GroundProgram, inside: &[bool]) {
        for (i, node) in gp.nodes.iter().enumerate() {
            if let NodeKind::Choice { group, .. } = node.kind {
                self.monotone[i] = inside[i] && gp.groups[group as usize].members.len() == 1;
            }
        }
        for (members, cyclic) in &self.components {
            let all = |m: &Vec<bool>, n: NodeId| {
                gp.node(n).bodies.iter().all(|&b| {
                    gp.bodies[b as usize].iter().all(|l| {
                        !l.is_neg() && (m[l.node().0 as usize] || members.contains(&l.node()))
                    })
                })
            };
            let ok = if *cyclic {
                members.iter().all(|&v| all(&self.monotone, v))
            } else {
                all(&self.monotone, members[0])
            };
            for &v in members {
                self.monotone[v.0 as usize] = ok;
            }
        }
    }

    /// The supports of the cone's nodes, and from them the classes of every body's literals
    /// and every node's bodies. Skipped (every support unknown, so one class everywhere) on
    /// cones too large for the bitsets.
    fn find_classes(&mut self, gp: &GroundProgram, inside: &[bool]) -> Vec<Support> {
        let mut support: Vec<Support> = vec![None; gp.nodes.len()];
        let words = self.groups.len().div_ceil(64);
        let nodes = inside.iter().filter(|&&b| b).count();
        if words == 0 || words.saturating_mul(nodes) > 1 << 23 {
            return support;
        }
        let slot: rustc_hash::FxHashMap<u32, usize> = self
            .groups
            .iter()
            .enumerate()
            .map(|(i, &g)| (g, i))
            .collect();
        for (i, node) in gp.nodes.iter().enumerate() {
            if let (true, NodeKind::Choice { group, .. }) = (inside[i], &node.kind) {
                let mut s = vec![0u64; words].into_boxed_slice();
                let k = slot[group];
                s[k / 64] |= 1 << (k % 64);
                support[i] = Some(s);
            }
        }
        let mut member = vec![false; gp.nodes.len()];
        for (members, cyclic) in &self.components {
            if *cyclic {
                // A cycle's members share one support: the groups below any of them.
                members.iter().for_each(|v| member[v.0 as usize] = true);
                let mut union = vec![0u64; words];
                let mut known = true;
                for &v in members {
                    for &b in &gp.node(v).bodies {
                        for l in gp.bodies[b as usize].iter() {
                            if member[l.node().0 as usize] {
                                continue;
                            }
                            match &support[l.node().0 as usize] {
                                Some(s) => {
                                    union.iter_mut().zip(s.iter()).for_each(|(a, b)| *a |= b)
                                }
                                None => known = false,
                            }
                        }
                    }
                }
                members.iter().for_each(|v| member[v.0 as usize] = false);
                for &v in members {
                    support[v.0 as usize] = known.then(|| union.clone().into_boxed_slice());
                }
                continue;
            }
            let v = members[0];
            let node = gp.node(v);
            let mut of_bodies: Vec<Support> = Vec::with_capacity(node.bodies.len());
            for &b in &node.bodies {
                let of_lits: Vec<&Support> = gp.bodies[b as usize]
                    .iter()
                    .map(|l| &support[l.node().0 as usize])
                    .collect();
                self.literal_classes[b as usize] = classes(&of_lits);
                of_bodies.push(join(&of_lits, words));
            }
            let refs: Vec<&Support> = of_bodies.iter().collect();
            let body_classes = classes(&refs);
            self.exclusive[v.0 as usize] = exclusive_classes(gp, &node.bodies, &body_classes);
            self.body_classes[v.0 as usize] = body_classes;
            support[v.0 as usize] = join(&refs, words);
        }
        support
    }
}

/// The union of some supports (unknown if any is, or if there are none to join).
fn join(parts: &[&Support], words: usize) -> Support {
    let mut union = vec![0u64; words];
    for p in parts {
        let s = p.as_ref()?;
        union.iter_mut().zip(s.iter()).for_each(|(a, b)| *a |= b);
    }
    Some(union.into_boxed_slice())
}

/// Classes of items by shared groups (an unknown support shares with everything); empty
/// when there would be one class, or too many items to number in a byte.
fn classes(items: &[&Support]) -> Box<[u8]> {
    if items.len() < 2 || items.len() > 255 || items.iter().any(|s| s.is_none()) {
        return Box::default();
    }
    // Each class: its union so far; an item joins (and merges) every class it meets.
    let mut unions: Vec<Vec<u64>> = Vec::new();
    let mut class_of: Vec<usize> = Vec::with_capacity(items.len());
    let mut renamed: Vec<usize> = Vec::new();
    for s in items.iter().map(|s| s.as_deref().unwrap_or(&[])) {
        let met: Vec<usize> = (0..unions.len())
            .filter(|&c| renamed[c] == c && unions[c].iter().zip(s).any(|(a, b)| a & b != 0))
            .collect();
        let c = match met.first() {
            Some(&c) => c,
            None => {
                unions.push(vec![0; s.len()]);
                renamed.push(unions.len() - 1);
                unions.len() - 1
            }
        };
        for &other in &met[1.min(met.len())..] {
            renamed[other] = c;
            let moved = std::mem::take(&mut unions[other]);
            unions[c].iter_mut().zip(moved).for_each(|(a, b)| *a |= b);
        }
        unions[c].iter_mut().zip(s).for_each(|(a, b)| *a |= b);
        class_of.push(c);
    }
    let root = |mut c: usize| {
        while renamed[c] != c {
            c = renamed[c];
        }
        c
    };
    let mut number: Vec<Option<u8>> = vec![None; unions.len()];
    let mut next = 0u8;
    let out: Box<[u8]> = class_of
        .iter()
        .map(|&c| {
            let r = root(c);
            *number[r].get_or_insert_with(|| {
                next += 1;
                next - 1
            })
        })
        .collect();
    if next <= 1 {
        Box::default()
    } else {
        out
    }
}

/// Per class of a node's bodies: whether every two of them exclude each other.
fn exclusive_classes(gp: &GroundProgram, bodies: &[u32], classes: &[u8]) -> Box<[bool]> {
    let class = |i: usize| classes.get(i).copied().unwrap_or(0) as usize;
    let count = (0..bodies.len()).map(|i| class(i) + 1).max().unwrap_or(0);
    let mut out = vec![true; count];
    if bodies.len() > 64 {
        return vec![false; count].into_boxed_slice();
    }
    for i in 0..bodies.len() {
        for j in i + 1..bodies.len() {
            if class(i) == class(j) && out[class(i)] {
                out[class(i)] = excludes(gp, bodies[i], bodies[j]);
            }
        }
    }
    out.into_boxed_slice()
}

/// Whether two bodies cannot hold together.
fn excludes(gp: &GroundProgram, a: u32, b: u32) -> bool {
    let (a, b) = (&gp.bodies[a as usize], &gp.bodies[b as usize]);
    a.iter().any(|&l| {
        b.iter().any(|&m| {
            m == l.negate()
                || (!l.is_neg()
                    && !m.is_neg()
                    && l != m
                    && matches!(
                        (&gp.node(l.node()).kind, &gp.node(m.node()).kind),
                        (NodeKind::Choice { group: g, .. }, NodeKind::Choice { group: h, .. }) if g == h
                    ))
        })
    })
}

/// The bounds of every node of a cone under one partial assignment.
pub struct Intervals {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    /// Scratch per class of a body's literals: (ΣL, ΠL, min U, count).
    scratch: Vec<(f64, f64, f64, f64)>,
    /// Scratch per class of a node's bodies: (max L or ΣL, ΣU, Π(1 − U)).
    class_sums: Vec<(f64, f64, f64)>,
}

impl Intervals {
    pub fn new(gp: &GroundProgram) -> Intervals {
        Intervals {
            lower: vec![0.0; gp.nodes.len()],
            upper: vec![0.0; gp.nodes.len()],
            scratch: Vec::new(),
            class_sums: Vec::new(),
        }
    }

    /// The bounds of a literal.
    pub fn of(&self, l: Lit) -> (f64, f64) {
        let n = l.node().0 as usize;
        if l.is_neg() {
            (1.0 - self.upper[n], 1.0 - self.lower[n])
        } else {
            (self.lower[n], self.upper[n])
        }
    }

    /// Evaluates the cone under `assigned` (per group: [`UNASSIGNED`] or an outcome).
    pub fn evaluate(&mut self, gp: &GroundProgram, cone: &Cone, assigned: &[u32]) {
        for &g in &cone.groups {
            let group = &gp.groups[g as usize];
            let a = assigned[g as usize];
            for &(index, node) in &group.members {
                let p = match a {
                    UNASSIGNED => group.probs[index as usize].clamp(0.0, 1.0),
                    _ if a == index => 1.0,
                    _ => 0.0,
                };
                self.lower[node.0 as usize] = p;
                self.upper[node.0 as usize] = p;
            }
        }
        for (members, cyclic) in &cone.components {
            if *cyclic {
                self.cycle(gp, members);
            } else {
                let v = members[0];
                let (lo, hi) = self.node(gp, cone, v);
                self.lower[v.0 as usize] = lo;
                self.upper[v.0 as usize] = hi;
            }
        }
    }

    /// An AND: within a class of dependent literals `[max(ΣL − (k−1), ΠL if monotone),
    /// min U]`, the product over the independent classes.
    fn body(&mut self, gp: &GroundProgram, cone: &Cone, b: u32, monotone: bool) -> (f64, f64) {
        let lits = &gp.bodies[b as usize];
        let classes = &cone.literal_classes[b as usize];
        self.scratch.clear();
        for (i, &l) in lits.iter().enumerate() {
            let c = classes.get(i).copied().unwrap_or(0) as usize;
            if c >= self.scratch.len() {
                self.scratch.resize(c + 1, (0.0, 1.0, 1.0, 0.0));
            }
            let (lo, hi) = self.of(l);
            let s = &mut self.scratch[c];
            s.0 += lo;
            s.1 *= lo;
            s.2 = s.2.min(hi);
            s.3 += 1.0;
        }
        let (mut lo, mut hi) = (1.0, 1.0);
        for &(sum, product, min_hi, k) in &self.scratch {
            let frechet = (sum - (k - 1.0)).max(0.0);
            let l = if monotone {
                frechet.max(product)
            } else {
                frechet
            };
            lo *= l.min(min_hi);
            hi *= min_hi;
        }
        (lo, hi)
    }

    /// An OR: within a class of dependent bodies `[ΣL, ΣU]` if they exclude each other, else
    /// `[max L, min(ΣU, 1 − Π(1 − U) if monotone)]`; `1 − Π(1 − ·)` over the classes.
    fn node(&mut self, gp: &GroundProgram, cone: &Cone, v: NodeId) -> (f64, f64) {
        let node = gp.node(v);
        if node.certain {
            return (1.0, 1.0);
        }
        let monotone = cone.monotone[v.0 as usize];
        let classes = &cone.body_classes[v.0 as usize];
        let exclusive = &cone.exclusive[v.0 as usize];
        // Per class: (max L, or ΣL where the bodies exclude each other; ΣU; Π(1 − U)).
        self.class_sums.clear();
        for (i, &b) in node.bodies.iter().enumerate() {
            let (lo, hi) = self.body(gp, cone, b, monotone);
            if lo >= 1.0 {
                return (1.0, 1.0);
            }
            let c = classes.get(i).copied().unwrap_or(0) as usize;
            if c >= self.class_sums.len() {
                self.class_sums.resize(c + 1, (0.0, 0.0, 1.0));
            }
            let slot = &mut self.class_sums[c];
            if exclusive.get(c).copied().unwrap_or(false) {
                slot.0 += lo;
            } else {
                slot.0 = slot.0.max(lo);
            }
            slot.1 += hi;
            slot.2 *= 1.0 - hi;
        }
        let (mut miss_lo, mut miss_hi) = (1.0, 1.0);
        for &(lo, sum_hi, miss) in &self.class_sums {
            let mut hi = sum_hi.min(1.0);
            if monotone {
                hi = hi.min(1.0 - miss);
            }
            miss_lo *= 1.0 - lo.min(hi);
            miss_hi *= 1.0 - hi;
        }
        (1.0 - miss_lo, 1.0 - miss_hi)
    }

    /// The least set of members closed under "some body holds", a literal holding when it
    /// possibly does (`possible`: the members' upper bounds become 1) or surely does (their
    /// lower bounds become 1).
    fn crisp_fixpoint(&mut self, gp: &GroundProgram, members: &[NodeId], possible: bool) {
        let holds = |s: &Self, l: Lit| {
            let (lo, hi) = s.of(l);
            if possible {
                hi > 0.0
            } else {
                lo >= 1.0
            }
        };
        loop {
            let mut changed = false;
            for &v in members {
                let done = if possible {
                    self.upper[v.0 as usize] > 0.0
                } else {
                    self.lower[v.0 as usize] >= 1.0
                };
                if done {
                    continue;
                }
                let node = gp.node(v);
                let derived = node.certain
                    || node
                        .bodies
                        .iter()
                        .any(|&b| gp.bodies[b as usize].iter().all(|&l| holds(self, l)));
                if derived {
                    if possible {
                        self.upper[v.0 as usize] = 1.0;
                    } else {
                        self.lower[v.0 as usize] = 1.0;
                    }
                    changed = true;
                }
            }
            if !changed {
                return;
            }
        }
    }

    /// A positive cycle: which members can still hold (the greatest set closed under
    /// "some body may hold") and lower bounds from the least fixpoint iterated from 0.
    fn cycle(&mut self, gp: &GroundProgram, members: &[NodeId]) {
        for &v in members {
            self.lower[v.0 as usize] = 0.0;
            self.upper[v.0 as usize] = 0.0;
        }
        // Possible: the least fixpoint of "some body has no literal that surely fails".
        self.crisp_fixpoint(gp, members, true);
        // Upper bounds: union-bound iterates from there downwards. `P ≤ Σ_b min_l P(l)` holds
        // for the members' probabilities, so every iterate from bounds above `P` stays above.
        for _ in 0..members.len().clamp(2, 64) {
            let mut changed = false;
            for &v in members {
                if self.upper[v.0 as usize] <= 0.0 || gp.node(v).certain {
                    continue;
                }
                let mut hi = 0.0;
                for &b in &gp.node(v).bodies {
                    let lits = &gp.bodies[b as usize];
                    hi += lits.iter().map(|&l| self.of(l).1).fold(1.0, f64::min);
                }
                if hi < self.upper[v.0 as usize] - 1e-15 {
                    self.upper[v.0 as usize] = hi;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        // Surely true: the least fixpoint of "some body's literals all surely hold".
        self.crisp_fixpoint(gp, members, false);
        // Better lower bounds: Fréchet iterates from there, a bounded number of rounds.
        for _ in 0..members.len().clamp(2, 64) {
            let mut changed = false;
            for &v in members {
                let mut lo: f64 = self.lower[v.0 as usize];
                for &b in &gp.node(v).bodies {
                    let lits = &gp.bodies[b as usize];
                    let sum: f64 = lits.iter().map(|&l| self.of(l).0).sum();
                    lo = lo.max(sum - (lits.len() as f64 - 1.0));
                }
                let lo = lo.min(self.upper[v.0 as usize]);
                if lo > self.lower[v.0 as usize] + 1e-15 {
                    self.lower[v.0 as usize] = lo;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
}
