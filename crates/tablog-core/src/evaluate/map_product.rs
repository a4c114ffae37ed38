//! The semiring of joint MAP: max-product over the MAP levels (the first `k`, the query facts'
//! variables), sum-product (probabilities) below them.
//!
//! Every node at a level `≥ k` gets its probability, so the value of a node above is the
//! largest `P(q ∧ e)` over the assignments `q` of the MAP variables below it. A MAP level an
//! edge skips takes its more probable value (factor `max(w, 1 − w)`); a skipped chance level
//! sums to one. [`crate::evaluate::flat::argmax_path`] reads the maximiser off the MAP levels.

use crate::evaluate::semiring::{Maximising, Probability, Semiring};

/// [`Probability`] below the MAP levels, maximising at them.
pub struct MapProduct<'a> {
    pub probability: Probability<'a>,
    /// The number of MAP levels (they come first).
    pub map_levels: u32,
}

impl MapProduct<'_> {
    fn best(&self, level: u32) -> f64 {
        let (t, f) = self.probability.weights(level);
        t.max(f)
    }
}

impl Semiring for MapProduct<'_> {
    type Value = f64;
    fn zero(&self) -> f64 {
        self.probability.zero()
    }
    fn one(&self) -> f64 {
        self.probability.one()
    }
    fn plus(&self, a: f64, b: f64) -> f64 {
        self.probability.plus(a, b)
    }
    fn times(&self, a: f64, b: f64) -> f64 {
        self.probability.times(a, b)
    }
    fn weights(&self, level: u32) -> (f64, f64) {
        self.probability.weights(level)
    }
    /// The maximised levels do not sum to one.
    fn normalised(&self) -> bool {
        false
    }
    fn plus_at(&self, level: u32, a: f64, b: f64) -> f64 {
        if level < self.map_levels {
            a.max(b)
        } else {
            a + b
        }
    }
    /// The product of the best weights of the MAP levels in `from..to`.
    fn skipped(&self, from: u32, to: u32) -> f64 {
        (from..to.min(self.map_levels))
            .map(|l| self.best(l))
            .product()
    }
}

impl Maximising for MapProduct<'_> {
    fn maximises(&self, level: u32) -> bool {
        level < self.map_levels
    }
    /// Ties (within a relative 1e-12) go to the false branch.
    fn takes_hi(&self, hi: f64, lo: f64) -> bool {
        hi > lo * (1.0 + 1e-12)
    }
}
