//! The flat circuit and the one evaluator over it: the BDD nodes reachable from some roots,
//! copied once into an index arena in which children precede parents → every node's value in
//! a [`Semiring`], by one ascending sweep (or a sweep over part of it: the DT search's bands,
//! MAP's maximised levels), and a maximising path down from a root for the max semirings.
//!
//! Used by every evaluation: `evaluate` (probabilities, log-probabilities, and the paired
//! count and downward pass over the same arena), `mpe`, `map`, `dt` (decision supports, the
//! search's exact values and bounds per band) and `lfi` (one sweep per EM iteration).
//!
//! Index 0 is FALSE and 1 is TRUE, as in the BDD; the terminals' level is the number of
//! variables (below every variable), so an edge into a terminal skips the levels down to the
//! end. Two orders: the BDD's own (ascending arena index, [`Flat::new`]), which every sweep
//! whose numbers accumulate over parents (the downward pass, the paired count) relies on, and
//! deepest level first ([`Flat::deepest_first`]), whose level bands the DT search re-evaluates
//! one at a time. A node's value depends only on its children's, so both orders give the same
//! values.
//!
//! **Smoothing.** An edge from a node at level `l` to a child at level `t` skips the levels
//! from [`Semiring::open_after`] (`l + 1` unless the semiring says otherwise) to `t`; their
//! factor is [`Semiring::skipped`], which a normalised semiring never computes (it is one). A
//! branch's value is `(w ⊗ skipped) ⊗ child` and the node's is their [`Semiring::plus_at`].

use crate::circuit::bdd::{BddNode, BddRef};
use crate::circuit::Circuit;
use crate::evaluate::semiring::{Maximising, Semiring};
use std::ops::Range;

/// The reachable part of a circuit, children first.
pub struct Flat {
    /// Per node: its variable's level (the number of variables for the two terminals) and its
    /// children's flat indices (one record, for the descents' random accesses).
    pub nodes: Vec<BddNode>,
    /// The flat index of each root, in the order given.
    pub roots: Vec<u32>,
}

/// Marks of [`mark`]: a node not reachable from the roots.
const UNSEEN: u32 = u32::MAX;
const SEEN: u32 = u32::MAX - 1;

/// Per BDD node, [`SEEN`] if it is reachable from `roots` (else [`UNSEEN`]), and the number of
/// reachable inner nodes: one descending pass (children have smaller indices).
fn mark(circuit: &Circuit, roots: &[BddRef]) -> (Vec<u32>, usize) {
    let nodes = &circuit.bdd.nodes;
    let mut index = vec![UNSEEN; nodes.len()];
    for &r in roots {
        index[r as usize] = SEEN;
    }
    let mut count = 0;
    for i in (2..nodes.len()).rev() {
        if index[i] == SEEN {
            count += 1;
            let n = nodes[i];
            index[n.lo as usize] = SEEN;
            index[n.hi as usize] = SEEN;
        }
    }
    (index, count)
}

impl Flat {
    /// The nodes reachable from `roots`, in the BDD's order.
    pub fn new(circuit: &Circuit, roots: &[BddRef]) -> Flat {
        let (mut index, count) = mark(circuit, roots);
        let mut flat = Flat::with_terminals(circuit, count, &mut index);
        for i in 2..index.len() {
            if index[i] == SEEN {
                flat.push(circuit, &mut index, i as BddRef);
            }
        }
        flat.roots = roots.iter().map(|&r| index[r as usize]).collect();
        flat
    }

    /// The nodes reachable from `roots`, deepest level first (the BDD's order within a level).
    pub fn deepest_first(circuit: &Circuit, roots: &[BddRef]) -> Flat {
        let bdd = &circuit.bdd;
        let (mut index, count) = mark(circuit, roots);
        let mut order: Vec<BddRef> = (2..index.len())
            .filter(|&i| index[i] == SEEN)
            .map(|i| i as BddRef)
            .collect();
        // Children always lie deeper than their parents.
        order.sort_by_key(|&i| std::cmp::Reverse(bdd.level(i)));
        let mut flat = Flat::with_terminals(circuit, count, &mut index);
        for i in order {
            flat.push(circuit, &mut index, i);
        }
        flat.roots = roots.iter().map(|&r| index[r as usize]).collect();
        flat
    }

    /// The two terminals, room for `count` more nodes; maps the terminals in `index`.
    fn with_terminals(circuit: &Circuit, count: usize, index: &mut [u32]) -> Flat {
        let terminal = circuit.vars.len() as u32;
        let mut nodes = Vec::with_capacity(2 + count);
        for t in 0..2 {
            index[t as usize] = t;
            nodes.push(BddNode {
                level: terminal,
                lo: t,
                hi: t,
            });
        }
        Flat {
            nodes,
            roots: Vec::new(),
        }
    }

    /// Appends BDD node `i`, whose children are already in (`index` maps them).
    #[inline(always)]
    fn push(&mut self, circuit: &Circuit, index: &mut [u32], i: BddRef) {
        let n = circuit.bdd.nodes[i as usize];
        index[i as usize] = self.nodes.len() as u32;
        self.nodes.push(BddNode {
            level: n.level,
            lo: index[n.lo as usize],
            hi: index[n.hi as usize],
        });
    }

    /// Number of nodes, the two terminals included.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// The number of variable levels (the terminals' level).
    pub fn levels(&self) -> u32 {
        self.nodes[0].level
    }

    /// True when only the terminals are there.
    pub fn is_empty(&self) -> bool {
        self.len() == 2
    }

    /// The nodes reachable from `roots` (flat indices).
    pub fn reachable(&self, roots: &[u32]) -> Vec<bool> {
        let mut seen = vec![false; self.len()];
        for &r in roots {
            seen[r as usize] = true;
        }
        for i in (2..self.len()).rev() {
            if seen[i] {
                let n = self.nodes[i];
                seen[n.lo as usize] = true;
                seen[n.hi as usize] = true;
            }
        }
        seen
    }
}

/// The value of every node of `flat` (FALSE is zero, TRUE one).
pub fn sweep<S: Semiring>(flat: &Flat, s: &S) -> Vec<S::Value> {
    let mut value = vec![s.zero(); flat.len()];
    value[1] = s.one();
    sweep_range(flat, s, &mut value, 2..flat.len());
    value
}

/// Re-evaluates the nodes in `range` from their children's values in `value`.
pub fn sweep_range<S: Semiring>(flat: &Flat, s: &S, value: &mut [S::Value], range: Range<usize>) {
    sweep_nodes(flat, s, value, range);
}

/// Re-evaluates the nodes `nodes` (in ascending order) from their children's values in `value`.
pub fn sweep_nodes<S: Semiring>(
    flat: &Flat,
    s: &S,
    value: &mut [S::Value],
    nodes: impl IntoIterator<Item = usize>,
) {
    for i in nodes {
        let (hi, lo) = branches(flat, s, value, i);
        value[i] = s.plus_at(flat.nodes[i].level, hi, lo);
    }
}

/// The values of node `i`'s two branches: `(w(x) ⊗ skipped) ⊗ hi` and `(w(¬x) ⊗ skipped) ⊗ lo`.
#[inline(always)]
pub fn branches<S: Semiring>(
    flat: &Flat,
    s: &S,
    value: &[S::Value],
    i: usize,
) -> (S::Value, S::Value) {
    let BddNode { level, lo, hi } = flat.nodes[i];
    let (hi, lo) = (hi as usize, lo as usize);
    let (wt, wf) = s.weights(level);
    if s.normalised() {
        return (s.times(wt, value[hi]), s.times(wf, value[lo]));
    }
    let hi_gap = s.skipped(s.open_after(level, true), flat.nodes[hi].level);
    let lo_gap = s.skipped(s.open_after(level, false), flat.nodes[lo].level);
    (
        s.times(s.times(wt, hi_gap), value[hi]),
        s.times(s.times(wf, lo_gap), value[lo]),
    )
}

/// The value of root `k` (an index into `flat.roots`): its node's value times the factor of
/// the levels above it.
pub fn root_value<S: Semiring>(flat: &Flat, s: &S, value: &[S::Value], k: usize) -> S::Value {
    let r = flat.roots[k] as usize;
    if s.normalised() {
        return value[r];
    }
    s.times(s.skipped(0, flat.nodes[r].level), value[r])
}

/// The values of all roots, in order.
pub fn root_values<S: Semiring>(flat: &Flat, s: &S, value: &[S::Value]) -> Vec<S::Value> {
    (0..flat.roots.len())
        .map(|k| root_value(flat, s, value, k))
        .collect()
}

/// A maximising path down from root `k` through the levels the semiring maximises: `(level,
/// hi taken)` per node, top down (the branch whose value [`Maximising::takes_hi`]). The
/// levels the path skips are the caller's to fill (see [`Semiring::skipped`]).
pub fn argmax_path<S: Maximising>(
    flat: &Flat,
    s: &S,
    value: &[S::Value],
    k: usize,
) -> Vec<(u32, bool)> {
    let mut path = Vec::new();
    let mut f = flat.roots[k] as usize;
    while f > 1 && s.maximises(flat.nodes[f].level) {
        let (hi, lo) = branches(flat, s, value, f);
        let take_hi = s.takes_hi(hi, lo);
        let n = flat.nodes[f];
        path.push((n.level, take_hi));
        f = if take_hi { n.hi } else { n.lo } as usize;
    }
    path
}
