//! The bounds semiring of the DT search: `(upper, lower)` pairs of probabilities over free
//! decisions.
//!
//! At a chance variable both bounds are weighted sums, as probabilities are; at a decision
//! variable (weights one) the upper bound is the better branch and the lower bound the worse,
//! so every strategy's probability of the node lies between the two. The exact value under a
//! complete strategy is the [`crate::evaluate::semiring::Probability`] semiring with each
//! decision's weight 1 or 0.

use crate::evaluate::semiring::Semiring;

pub struct Bounds<'a> {
    /// Chance variables' weights by level (decision levels are not read).
    pub weights: &'a [f64],
    /// Whether each level is a free decision.
    pub decision: &'a [bool],
}

impl Semiring for Bounds<'_> {
    /// `(upper, lower)`.
    type Value = (f64, f64);
    fn zero(&self) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn one(&self) -> (f64, f64) {
        (1.0, 1.0)
    }
    fn plus(&self, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        (a.0 + b.0, a.1 + b.1)
    }
    fn times(&self, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        (a.0 * b.0, a.1 * b.1)
    }
    fn weights(&self, level: u32) -> ((f64, f64), (f64, f64)) {
        if self.decision[level as usize] {
            ((1.0, 1.0), (1.0, 1.0))
        } else {
            let w = self.weights[level as usize];
            ((w, w), (1.0 - w, 1.0 - w))
        }
    }
    /// Chance weights sum to one, and a decision's two ones bound to one.
    fn normalised(&self) -> bool {
        true
    }
    fn plus_at(&self, level: u32, a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        if self.decision[level as usize] {
            (a.0.max(b.0), a.1.min(b.1))
        } else {
            self.plus(a, b)
        }
    }
}
