//! The semiring interface every circuit evaluation goes through, and its two base instances:
//! probabilities and log-probabilities. The others have a file each: [`super::max_product`]
//! (MPE), [`super::map_product`] (joint MAP), [`super::bounds`] (the DT search's bounds); the
//! evaluator is [`super::flat`].

/// A commutative semiring with the weights of a variable's two literals, and the hooks of a
/// mixed or non-normalised evaluation (each with the plain semiring's default).
pub trait Semiring {
    type Value: Copy;
    fn zero(&self) -> Self::Value;
    fn one(&self) -> Self::Value;
    fn plus(&self, a: Self::Value, b: Self::Value) -> Self::Value;
    fn times(&self, a: Self::Value, b: Self::Value) -> Self::Value;
    /// Weights of (variable true, variable false) for the variable at `level`.
    fn weights(&self, level: u32) -> (Self::Value, Self::Value);
    /// True if `plus(w_true, w_false) == one` for every variable: skipped variables then need
    /// no smoothing factor, and [`Semiring::skipped`] is never asked.
    fn normalised(&self) -> bool;

    /// `⊕` over the two values of the variable at `level`: [`Semiring::plus`], unless the
    /// evaluation maximises at some levels (MAP over its levels, the DT bounds over decisions).
    fn plus_at(&self, level: u32, a: Self::Value, b: Self::Value) -> Self::Value {
        let _ = level;
        self.plus(a, b)
    }

    /// The factor of the levels `from..to` that an edge skips: `⊗ (w(x) ⊕ w(¬x))` over them.
    fn skipped(&self, from: u32, to: u32) -> Self::Value {
        let mut acc = self.one();
        if !self.normalised() {
            for l in from..to {
                let (t, f) = self.weights(l);
                acc = self.times(acc, self.plus_at(l, t, f));
            }
        }
        acc
    }

    /// The first level still undecided on the `hi` (true) or low branch of a node at `level`:
    /// the next one, unless a true variable settles more (MPE: the rest of its AD group).
    fn open_after(&self, level: u32, hi: bool) -> u32 {
        let _ = hi;
        level + 1
    }
}

/// A semiring that maximises at some levels, with the tie-break of the descent that recovers
/// a maximiser ([`super::flat::argmax_path`]).
pub trait Maximising: Semiring {
    /// Whether [`Semiring::plus_at`] is a maximum at `level`.
    fn maximises(&self, level: u32) -> bool;
    /// Whether the true branch (value `hi`) is taken over the false one (`lo`).
    fn takes_hi(&self, hi: Self::Value, lo: Self::Value) -> bool;
}

/// Probabilities: (+, ×) over f64 with the circuit's variable weights.
pub struct Probability<'a> {
    pub weights: &'a [f64],
}

impl Semiring for Probability<'_> {
    type Value = f64;
    fn zero(&self) -> f64 {
        0.0
    }
    fn one(&self) -> f64 {
        1.0
    }
    fn plus(&self, a: f64, b: f64) -> f64 {
        a + b
    }
    fn times(&self, a: f64, b: f64) -> f64 {
        a * b
    }
    fn weights(&self, level: u32) -> (f64, f64) {
        let w = self.weights[level as usize];
        (w, 1.0 - w)
    }
    fn normalised(&self) -> bool {
        true
    }
}

/// Log-probabilities: (logaddexp, +), for long products that would underflow.
pub struct LogProbability {
    /// `(ln w, ln(1 − w))` by level.
    logs: Vec<(f64, f64)>,
}

impl LogProbability {
    pub fn new(weights: &[f64]) -> LogProbability {
        LogProbability {
            logs: weights.iter().map(|&w| (w.ln(), (1.0 - w).ln())).collect(),
        }
    }
}

impl Semiring for LogProbability {
    type Value = f64;
    fn zero(&self) -> f64 {
        f64::NEG_INFINITY
    }
    fn one(&self) -> f64 {
        0.0
    }
    fn plus(&self, a: f64, b: f64) -> f64 {
        log_add(a, b)
    }
    fn times(&self, a: f64, b: f64) -> f64 {
        a + b
    }
    fn weights(&self, level: u32) -> (f64, f64) {
        self.logs[level as usize]
    }
    fn normalised(&self) -> bool {
        true
    }
}

/// `ln(e^a + e^b)` without overflow or underflow.
pub fn log_add(a: f64, b: f64) -> f64 {
    if a == f64::NEG_INFINITY {
        return b;
    }
    if b == f64::NEG_INFINITY {
        return a;
    }
    let (hi, lo) = if a > b { (a, b) } else { (b, a) };
    hi + (lo - hi).exp().ln_1p()
}
