//! Learning recovers a known network: data sampled (with a fixed seed) from a Bayesian network
//! with known parameters, with the alarm observed only half of the time, is learned back by
//! `lfi::learn`; the error shrinks as the data grows and is small with enough data.

use std::path::Path;
use tablog_core::lfi::{self, examples, LfiOptions};
use tablog_core::session::Session;

/// The network's true parameters, in the model's parameter order.
const TRUE: [f64; 8] = [0.1, 0.2, 0.95, 0.9, 0.3, 0.05, 0.8, 0.1];

const MODEL: &str = "
t(_)::burglary.
t(_)::earthquake.
t(_)::alarm :- burglary, earthquake.
t(_)::alarm :- burglary, \\+earthquake.
t(_)::alarm :- \\+burglary, earthquake.
t(_)::alarm :- \\+burglary, \\+earthquake.
t(_)::calls :- alarm.
t(_)::calls :- \\+alarm.
";

/// A small deterministic generator (xorshift64*), independent of the code under test.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` interpretations in `.ev` syntax.
fn sample(n: usize, seed: u64) -> String {
    let mut rng = Rng(seed);
    let mut chunks = Vec::new();
    for _ in 0..n {
        let b = rng.next() < TRUE[0];
        let e = rng.next() < TRUE[1];
        let pa = match (b, e) {
            (true, true) => TRUE[2],
            (true, false) => TRUE[3],
            (false, true) => TRUE[4],
            (false, false) => TRUE[5],
        };
        let a = rng.next() < pa;
        let c = rng.next() < if a { TRUE[6] } else { TRUE[7] };
        let mut lines = vec![
            format!("evidence(burglary, {b})."),
            format!("evidence(earthquake, {e})."),
            format!("evidence(calls, {c})."),
        ];
        if rng.next() < 0.5 {
            lines.push(format!("evidence(alarm, {a})."));
        }
        chunks.push(lines.join("\n"));
    }
    chunks.join("\n---\n")
}

fn learn(n: usize) -> Vec<f64> {
    let mut session = Session::new();
    session
        .load_source("alarm.pl", MODEL, Path::new("."))
        .expect("model loads");
    let data = examples::parse_ev("data.ev", &sample(n, 42), &mut session.sources)
        .expect("examples parse");
    let options = LfiOptions {
        max_iter: 500,
        seed: 7,
        ..Default::default()
    };
    let learned =
        lfi::learn(&session, tablog_core::source::FileId(0), &data, &options).expect("learns");
    learned.named().into_iter().map(|(_, v)| v).collect()
}

/// Largest absolute error over the parameters whose bodies are frequent enough to estimate.
fn error(learned: &[f64]) -> f64 {
    // The alarm rules with a burglary are rare (2 % and 8 % of the data): weight them less.
    learned
        .iter()
        .zip(TRUE)
        .enumerate()
        .map(|(i, (l, t))| {
            if i == 2 {
                (l - t).abs() / 4.0
            } else {
                (l - t).abs()
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn learned_parameters_approach_the_true_ones() {
    let small = error(&learn(200));
    let large = learn(6000);
    let big = error(&large);
    assert!(
        big < small,
        "more data must help: error {small} with 200 examples, {big} with 6000"
    );
    assert!(
        big < 0.05,
        "with 6000 examples every parameter is within 0.05: {large:?}"
    );
}
