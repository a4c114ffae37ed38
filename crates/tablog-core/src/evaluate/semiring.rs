//! The semiring interface every circuit evaluation goes through.

/// A commutative semiring with the weights of a variable's two literals.
pub trait Semiring {
    type Value: Copy;
    fn zero(&self) -> Self::Value;
    fn one(&self) -> Self::Value;
    fn plus(&self, a: Self::Value, b: Self::Value) -> Self::Value;
    fn times(&self, a: Self::Value, b: Self::Value) -> Self::Value;
    /// Weights of (variable true, variable false) for the variable at `level`.
    fn weights(&self, level: u32) -> (Self::Value, Self::Value);
    /// True if `plus(w_true, w_false) == one` for every variable: skipped variables then need
    /// no smoothing factor.
    fn normalised(&self) -> bool;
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
pub struct LogProbability<'a> {
    pub weights: &'a [f64],
}

impl Semiring for LogProbability<'_> {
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
        let w = self.weights[level as usize];
        (w.ln(), (1.0 - w).ln())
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
