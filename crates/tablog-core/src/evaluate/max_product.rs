//! The max-product semiring of MPE, in log space: (max, +) over `ln w`, maximising group-wise.
//!
//! The circuit encodes an annotated disjunction with heads h1..hk sequentially
//! (`hj = ¬b1 ∧ … ∧ ¬b(j−1) ∧ bj`), so a world is not an assignment of the variables: once `bj`
//! is true the later levels of the group are irrelevant and are *summed* (their factor is 1),
//! not maximised ([`Semiring::open_after`] is the group's end on a true branch), and a group
//! with no head true takes its "none" probability `1 − Σ p`. A level the BDD skips is
//! therefore maximised group-wise: `best(l) = max(w(l), (1 − w(l)) · best(l + 1))` within a
//! group, which is the most probable remaining head (or none) given that the earlier heads are
//! false. (Reduction guarantees that a path enters a group at its first level or skips it
//! whole, and leaves it right after its true head.) [`MaxProduct::fill_skipped`] recovers the
//! maximiser of a skipped stretch; [`crate::evaluate::flat::argmax_path`] the rest.

use crate::circuit::Circuit;
use crate::evaluate::semiring::{LogProbability, Maximising, Semiring};

/// Per-level tables of the group-wise maximisation (all in log space).
pub struct MaxProduct {
    /// `(ln w, ln(1 − w))` by level, and the product (+) of log space.
    logs: LogProbability,
    levels: u32,
    /// First level of each level's choice group, and the level after its last.
    pub group_start: Vec<u32>,
    pub group_end: Vec<u32>,
    /// `ln best(l)`: the best completion of `l`'s group from `l` on, earlier heads false.
    suffix: Vec<f64>,
    /// `cum[l]`: sum of `suffix` over the group starts below `l` (whole skipped groups).
    cum: Vec<f64>,
}

impl MaxProduct {
    pub fn new(circuit: &Circuit) -> MaxProduct {
        let n = circuit.vars.len();
        let weights: Vec<f64> = circuit.vars.iter().map(|v| v.weight).collect();
        let logs = LogProbability::new(&weights);
        let mut group_start = vec![0u32; n];
        let mut group_end = vec![n as u32; n];
        for l in 0..n {
            let same = l > 0 && circuit.vars[l - 1].group == circuit.vars[l].group;
            group_start[l] = if same { group_start[l - 1] } else { l as u32 };
        }
        for l in (0..n).rev() {
            let same = l + 1 < n && circuit.vars[l + 1].group == circuit.vars[l].group;
            group_end[l] = if same { group_end[l + 1] } else { l as u32 + 1 };
        }
        let mut suffix = vec![0.0; n];
        for l in (0..n).rev() {
            let next = if l as u32 + 1 == group_end[l] {
                0.0
            } else {
                suffix[l + 1]
            };
            let (lw, lnw) = logs.weights(l as u32);
            suffix[l] = lw.max(lnw + next);
        }
        let mut cum = vec![0.0; n + 1];
        for l in 0..n {
            cum[l + 1] = cum[l]
                + if group_start[l] == l as u32 {
                    suffix[l]
                } else {
                    0.0
                };
        }
        MaxProduct {
            logs,
            levels: n as u32,
            group_start,
            group_end,
            suffix,
            cum,
        }
    }

    /// Number of levels.
    pub fn len(&self) -> u32 {
        self.levels
    }

    /// True for a circuit without variables.
    pub fn is_empty(&self) -> bool {
        self.levels == 0
    }

    /// Sets the levels `from..to` of `assignment` to the maximiser of [`Semiring::skipped`].
    pub fn fill_skipped(&self, assignment: &mut [bool], from: u32, to: u32) {
        let mut l = from;
        while l < to {
            let end = self.group_end[l as usize];
            if to < end {
                return; // heads before `to` stay false
            }
            let next = if l + 1 == end {
                0.0
            } else {
                self.suffix[l as usize + 1]
            };
            let (lw, lnw) = self.logs.weights(l);
            if lw > lnw + next {
                assignment[l as usize] = true;
                l = end;
            } else {
                l += 1;
            }
        }
    }
}

impl Semiring for MaxProduct {
    type Value = f64;
    fn zero(&self) -> f64 {
        self.logs.zero()
    }
    fn one(&self) -> f64 {
        self.logs.one()
    }
    fn plus(&self, a: f64, b: f64) -> f64 {
        a.max(b)
    }
    fn times(&self, a: f64, b: f64) -> f64 {
        self.logs.times(a, b)
    }
    fn weights(&self, level: u32) -> (f64, f64) {
        self.logs.weights(level)
    }
    fn normalised(&self) -> bool {
        false
    }

    /// The best log-factor of the levels `from..to` that a BDD edge skips, where `from` is the
    /// first undecided level (a group start, or the level after a false head of its group).
    fn skipped(&self, from: u32, to: u32) -> f64 {
        if from >= to {
            return 0.0;
        }
        let end = self.group_end[from as usize];
        let falses = |a: u32, b: u32| (a..b).map(|l| self.logs.weights(l).1).sum::<f64>();
        if to < end {
            // Entering mid-group: only the path with the skipped heads false reaches `to`.
            return falses(from, to);
        }
        let start_to = if to == self.len() {
            to
        } else {
            self.group_start[to as usize]
        };
        self.suffix[from as usize] + self.cum[start_to as usize] - self.cum[end as usize]
            + falses(start_to, to)
    }

    /// A true head ends its group: the levels after it are irrelevant.
    fn open_after(&self, level: u32, hi: bool) -> u32 {
        if hi {
            self.group_end[level as usize]
        } else {
            level + 1
        }
    }
}

impl Maximising for MaxProduct {
    fn maximises(&self, _level: u32) -> bool {
        true
    }
    /// Ties (within 1e-12 in log space) go to the false branch.
    fn takes_hi(&self, hi: f64, lo: f64) -> bool {
        hi > lo + 1e-12
    }
}
