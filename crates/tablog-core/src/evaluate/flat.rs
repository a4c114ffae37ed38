//! The flat circuit and the one evaluator over it: the BDD nodes reachable from some roots,
//! copied once into an index arena in which children precede parents → every node's value in
//! a [`Semiring`], by one ascending sweep (or a sweep over a range of it, for the DT search's
//! bands), and a maximising path down from a root for the max semirings.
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

use crate::circuit::bdd::BddRef;
use crate::circuit::Circuit;
use crate::evaluate::semiring::{Maximising, Semiring};
use std::ops::Range;

/// The reachable part of a circuit, children first.
pub struct Flat {
    /// Per node: its variable's level (the number of variables for the two terminals).
    pub level: Vec<u32>,
    pub lo: Vec<u32>,
    pub hi: Vec<u32>,
    /// The flat index of each root, in the order given.
    pub roots: Vec<u32>,
}

impl Flat {
    /// The nodes reachable from `roots`, in the BDD's order.
    pub fn new(circuit: &Circuit, roots: &[BddRef]) -> Flat {
        let seen = circuit.bdd.reachable(roots);
        let order = (2..seen.len()).filter(|&i| seen[i]).map(|i| i as BddRef);
        Flat::copy(circuit, roots, order)
    }

    /// The nodes reachable from `roots`, deepest level first (the BDD's order within a level).
    pub fn deepest_first(circuit: &Circuit, roots: &[BddRef]) -> Flat {
        let bdd = &circuit.bdd;
        let seen = bdd.reachable(roots);
        let mut order: Vec<BddRef> = (2..seen.len())
            .filter(|&i| seen[i])
            .map(|i| i as BddRef)
            .collect();
        // Children always lie deeper than their parents.
        order.sort_by_key(|&i| std::cmp::Reverse(bdd.level(i)));
        Flat::copy(circuit, roots, order)
    }

    fn copy(circuit: &Circuit, roots: &[BddRef], order: impl IntoIterator<Item = BddRef>) -> Flat {
        let bdd = &circuit.bdd;
        let terminal = circuit.vars.len() as u32;
        let mut index = vec![u32::MAX; bdd.nodes.len()];
        index[0] = 0;
        index[1] = 1;
        let mut flat = Flat {
            level: vec![terminal; 2],
            lo: vec![0, 1],
            hi: vec![0, 1],
            roots: Vec::new(),
        };
        for i in order {
            let n = bdd.nodes[i as usize];
            index[i as usize] = flat.level.len() as u32;
            flat.level.push(n.level);
            flat.lo.push(index[n.lo as usize]);
            flat.hi.push(index[n.hi as usize]);
        }
        flat.roots = roots.iter().map(|&r| index[r as usize]).collect();
        flat
    }

    /// Number of nodes, the two terminals included.
    pub fn len(&self) -> usize {
        self.level.len()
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
                seen[self.lo[i] as usize] = true;
                seen[self.hi[i] as usize] = true;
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
    for i in range {
        let (hi, lo) = branches(flat, s, value, i);
        value[i] = s.plus_at(flat.level[i], hi, lo);
    }
}

/// The values of node `i`'s two branches: `(w(x) ⊗ skipped) ⊗ hi` and `(w(¬x) ⊗ skipped) ⊗ lo`.
#[inline]
pub fn branches<S: Semiring>(
    flat: &Flat,
    s: &S,
    value: &[S::Value],
    i: usize,
) -> (S::Value, S::Value) {
    let level = flat.level[i];
    let (hi, lo) = (flat.hi[i] as usize, flat.lo[i] as usize);
    let (wt, wf) = s.weights(level);
    if s.normalised() {
        return (s.times(wt, value[hi]), s.times(wf, value[lo]));
    }
    let hi_gap = s.skipped(s.open_after(level, true), flat.level[hi]);
    let lo_gap = s.skipped(s.open_after(level, false), flat.level[lo]);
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
    s.times(s.skipped(0, flat.level[r]), value[r])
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
    while f > 1 && s.maximises(flat.level[f]) {
        let (hi, lo) = branches(flat, s, value, f);
        let take_hi = s.takes_hi(hi, lo);
        path.push((flat.level[f], take_hi));
        f = if take_hi { flat.hi[f] } else { flat.lo[f] } as usize;
    }
    path
}
