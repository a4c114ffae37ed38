//! Budgets: a program far too large for exact inference, run with a tiny `--max-nodes`,
//! `--max-memory` or `--timeout`, must stop with a `CompilationLimit` / `GroundingLimit`
//! diagnostic that names the stage, the budget and the sizes reached — never a hang or an OOM
//! kill. Time bounds are asserted loosely (a hang guard, not a benchmark).

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Runs `tablog ARGS FILE` on a program of `tests/budgets/`: (exit status, stderr, wall time).
fn run(file: &str, args: &[&str]) -> (i32, String, Duration) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/budgets")
        .join(file);
    let start = Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_tablog"))
        .args(args)
        .arg(path)
        .output()
        .expect("run tablog");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        start.elapsed(),
    )
}

/// The message names the budget's stage and option, and how large things had grown.
fn assert_message(stderr: &str, class: &str, stage: &str, option: &str) {
    let flat = stderr.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat.contains(class), "{stderr}");
    assert!(flat.contains(stage), "{stderr}");
    assert!(flat.contains(option), "{stderr}");
    assert!(flat.contains("ground program"), "{stderr}");
}

#[test]
fn node_budget_stops_compilation() {
    let (code, stderr, _) = run("grid.pl", &["--strict", "--max-nodes", "20000", "-v"]);
    assert_eq!(code, 1, "{stderr}");
    assert_message(
        &stderr,
        "CompilationLimit",
        "compile stage exceeds its budget of 20000 nodes",
        "--max-nodes",
    );
    assert!(stderr.contains("tablog::circuit::node_budget"), "{stderr}");
    assert!(
        stderr
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .contains("circuit: 20000 BDD nodes"),
        "{stderr}"
    );
}

#[test]
fn memory_budget_stops_compilation() {
    let (code, stderr, _) = run("grid.pl", &["--strict", "--max-memory", "16", "-v"]);
    assert_eq!(code, 1, "{stderr}");
    assert_message(
        &stderr,
        "CompilationLimit",
        "compile stage ran out of memory",
        "--max-memory",
    );
    assert!(
        stderr.contains("tablog::circuit::memory_budget"),
        "{stderr}"
    );
    assert!(stderr.contains("16 MiB"), "{stderr}");
}

#[test]
fn time_budget_stops_compilation() {
    let (code, stderr, elapsed) = run("grid.pl", &["--strict", "--timeout", "0.5", "-v"]);
    assert_eq!(code, 1, "{stderr}");
    assert_message(
        &stderr,
        "CompilationLimit",
        "compile stage ran out of time",
        "--timeout",
    );
    assert!(stderr.contains("tablog::circuit::time_budget"), "{stderr}");
    assert!(elapsed < Duration::from_secs(30), "took {elapsed:?}");
}

/// Without `--strict`, a compilation that runs out of its budget gives way to the anytime
/// bounds: a note on stderr naming the budget, and `q: [lower, upper]` lines on stdout.
#[test]
fn spent_budget_prints_bounds() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/budgets/grid.pl");
    let out = Command::new(env!("CARGO_BIN_EXE_tablog"))
        .args(["--max-nodes", "20000", "--timeout", "3"])
        .arg(&path)
        .output()
        .expect("run tablog");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("exact inference stopped"), "{stderr}");
    assert!(stderr.contains("--max-nodes"), "{stderr}");
    assert!(!stdout.is_empty(), "{stderr}");
    for line in stdout.lines() {
        let (_, interval) = line.rsplit_once(":\t").expect("name:<TAB>[lo, hi]");
        let inner = interval
            .trim()
            .trim_start_matches('[')
            .trim_end_matches(']');
        let (lo, hi) = inner.split_once(", ").expect("two bounds");
        let (lo, hi): (f64, f64) = (lo.parse().unwrap(), hi.parse().unwrap());
        assert!((0.0..=hi).contains(&lo) && hi <= 1.0, "{line}");
    }
}

#[test]
fn time_budget_stops_grounding() {
    let (code, stderr, elapsed) = run("endless.pl", &["--timeout", "0.5", "-v"]);
    assert_eq!(code, 1, "{stderr}");
    assert_message(
        &stderr,
        "GroundingLimit",
        "ground stage ran out of time",
        "--timeout",
    );
    assert!(stderr.contains("tablog::ground::time_budget"), "{stderr}");
    assert!(elapsed < Duration::from_secs(30), "took {elapsed:?}");
}

#[test]
fn the_same_program_within_budget_answers() {
    // A small corner of the grid compiles well within the default budgets.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/budgets/grid.pl");
    let small = std::fs::read_to_string(path)
        .expect("read grid.pl")
        .replace("27", "3")
        .replace("(7,7)", "(1,1)");
    let mut session = tablog::session();
    session
        .load_source("small.pl", &small, Path::new("."))
        .expect("parses");
    let answers = session
        .probabilities(&tablog_core::session::RunOptions::default())
        .expect("answers");
    assert_eq!(answers.results.len(), 2);
}

/// Answers of `tests/budgets/FILE` under `options`.
fn answers_of(
    file: &str,
    options: &tablog_core::session::RunOptions,
) -> Result<Vec<tablog_core::session::Answer>, String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/budgets")
        .join(file);
    let text = std::fs::read_to_string(path).expect("read the program");
    let mut session = tablog::session();
    session
        .load_source(file, &text, Path::new("."))
        .expect("parses");
    match session.probabilities(options) {
        Ok(a) => Ok(a.results),
        Err(d) => Err(format!(
            "{:?}",
            d.iter().map(|x| x.class).collect::<Vec<_>>()
        )),
    }
}

#[test]
fn reproducible_compilation_grows_its_budget_and_keeps_the_limit() {
    // bn7 needs about 110k BDD nodes: past the first 64k round of the reproducible portfolio,
    // so the orders take turns again at 256k; the answers are those of the racing compiler.
    let raced = answers_of("bn7.pl", &tablog_core::session::RunOptions::default()).expect("raced");
    // The circuit's own budgets are under test: no variable elimination.
    let mut options = tablog_core::session::RunOptions {
        method: tablog_core::session::ExactMethod::Circuit,
        ..Default::default()
    };
    options.compile.reproducible = true;
    let in_turn = answers_of("bn7.pl", &options).expect("in turn");
    assert_eq!(raced.len(), in_turn.len());
    for (a1, a2) in raced.iter().zip(&in_turn) {
        let (n1, p1, p2) = (a1.name(), a1.probability, a2.probability);
        assert_eq!(a1.term, a2.term);
        assert!((p1 - p2).abs() < 1e-12, "{n1}: {p1} vs {p2}");
    }
    // Same again: to the last bit.
    assert_eq!(
        in_turn,
        answers_of("bn7.pl", &options).expect("in turn again")
    );
    // The growing rounds stop at max_nodes with the usual budget error.
    options.compile.max_nodes = 80_000;
    let err = answers_of("bn7.pl", &options).expect_err("over budget");
    assert!(err.contains("CompilationLimit"), "{err}");
}
