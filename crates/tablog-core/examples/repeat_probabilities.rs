//! The Rust side of the Python API's call-overhead measurement (crates/tablog-py/bench):
//! a model file → the time of N evaluations of its kept circuit (what a repeated
//! `Model.probabilities()` call does) and of N whole runs (parse excluded: ground, compile,
//! evaluate).
//!
//! `cargo run --release -p tablog-core --example repeat_probabilities -- FILE [N]`

use std::time::Instant;
use tablog_core::loader::FileSystem;
use tablog_core::session::{self, RunOptions};
use tablog_core::Session;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: repeat_probabilities FILE [N]");
    let n: u32 = args
        .next()
        .map_or(1000, |a| a.parse().expect("N is a number"));
    let mut session = Session::new().with_loader(std::sync::Arc::new(FileSystem::default()));
    if let Err(d) = session.load_file(std::path::Path::new(&path)) {
        eprintln!(
            "{}",
            tablog_core::diagnostics::render(&d, &session.sources, false)
        );
        std::process::exit(1);
    }
    let options = RunOptions::default();
    let (gp, output) = session.ground(&options).expect("grounds");
    let circuit = session.compile(&gp, &options).expect("compiles");
    let start = Instant::now();
    let mut checksum = 0.0;
    for _ in 0..n {
        let answers = session::answers(&gp, &circuit, output.clone(), &options).expect("evaluates");
        checksum += answers.results.iter().map(|a| a.probability).sum::<f64>();
    }
    let kept = start.elapsed().as_secs_f64() / f64::from(n);
    let start = Instant::now();
    for _ in 0..n {
        let answers = session.probabilities(&options).expect("runs");
        checksum += answers.results.iter().map(|a| a.probability).sum::<f64>();
    }
    let whole = start.elapsed().as_secs_f64() / f64::from(n);
    println!(
        "kept circuit: {:.2} us per call; whole run: {:.2} us per call (checksum {checksum:.6})",
        kept * 1e6,
        whole * 1e6
    );
}
