//! Golden tests: every `tests/golden/<stage>/<case>.pl` is run through the whole pipeline and
//! its output compared with the sibling `<case>.expected`.
//!
//! The expected file has one section: `----- QUERIES` with `name: probability` lines (sorted,
//! compared with an absolute tolerance of 1e-9), `----- DECISIONS` with `name: 0|1` lines and
//! `SCORE: value` (a DTProbLog or MAP strategy; decisions exact, score to 1e-9),
//! `----- PARAMETERS` with `name: value` lines in order and `ITERATIONS: n` (learning),
//! `----- LOG QUERIES` with `name: ln P(q | e)` lines (`% task: prob logspace`),
//! `----- ESTIMATES` with `name: estimate` lines (`% task: sample N SEED`),
//! `----- PROOFS` with `q :- proof: added probability` and `P(q): p` lines (`% task: explain`),
//! `----- MPE` with `atom: 0|1` lines and `PROBABILITY: P(w ∧ e)` (the most probable world), or
//! `----- ERROR` with the rendered diagnostic (compared exactly). The task is `tablog prob`,
//! except for a file with a line `% task: dt`, `% task: dt local`, `% task: map`,
//! `% task: map marginal`, `% task: mpe`, `% task: explain`, `% task: sample N SEED` or
//! `% task: lfi EXAMPLES [-s SEED] [-n N] [--nonormalize]`. Files ending in `.inc.pl` are only
//! loaded by other cases.
//!
//! Blessing: `UPDATE_GOLDEN=1 cargo test --test golden` rewrites every expected file that
//! differs, and a case without an `.expected` gets one on its first run; review with `git diff`.
//! Two guards keep a wrong output from being blessed by accident:
//! - a case that panics fails (its output is a `----- PANIC` section), in every mode: a panic
//!   is never written to an expected file, and an expected file holding one never passes;
//! - under `CI=true` nothing is written: a missing `.expected` fails, and `UPDATE_GOLDEN`
//!   is refused.

use std::path::{Path, PathBuf};
use tablog_core::diagnostics;
use tablog_core::dt::Strategy;
use tablog_core::session::{DtSearch, MapMode, RunOptions, Session};

const TOLERANCE: f64 = 1e-9;

/// The output of a case whose run panicked; never blessed, never a pass.
const PANIC: &str = "----- PANIC\n";

fn cases(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("golden dir")
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            cases(&p, out);
        } else if p.extension().is_some_and(|e| e == "pl")
            && !p.to_string_lossy().ends_with(".inc.pl")
        {
            out.push(p);
        }
    }
}

/// The `% task: ...` line of a case, if any.
fn task_of(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .find_map(|l| l.strip_prefix("% task:"))
        .map(|t| t.trim().to_string())
        .unwrap_or_default()
}

fn render_strategy(s: &Strategy) -> String {
    let mut out = String::from("----- DECISIONS\n");
    for c in &s.choices {
        out.push_str(&format!("{}: {}\n", c.term, u8::from(c.value)));
    }
    out.push_str(&format!("SCORE: {:.15}\n", s.score));
    out
}

/// The queries of the most probable world (every choice without queries) and `P(w ∧ e)`.
fn render_mpe(m: &tablog_core::mpe::Mpe) -> String {
    let mut out = String::from("----- MPE\n");
    for l in if m.queries.is_empty() {
        &m.choices
    } else {
        &m.queries
    } {
        out.push_str(&format!("{}: {}\n", l.term, u8::from(l.value)));
    }
    out.push_str(&format!("PROBABILITY: {:.15}\n", m.log_probability.exp()));
    out
}

/// Per query its proofs with the probability each adds (`q :- fail: 0`, `q :- true: 1`),
/// `P(q)` and, with evidence, `P(q | e)`.
fn render_explain(queries: &[tablog_core::explain::QueryProofs]) -> String {
    let mut out = String::from("----- PROOFS\n");
    for q in queries {
        match &q.proofs {
            Some(proofs) if !proofs.is_empty() && !q.certain => {
                for p in proofs {
                    let lits: Vec<String> = p.literals.iter().map(|l| l.to_string()).collect();
                    out.push_str(&format!(
                        "{} :- {}: {:.15}\n",
                        q.term,
                        lits.join(", "),
                        p.added
                    ));
                }
            }
            _ if q.certain => out.push_str(&format!("{} :- true: 1\n", q.term)),
            _ => out.push_str(&format!("{} :- fail: 0\n", q.term)),
        }
        out.push_str(&format!("P({}): {:.15}\n", q.term, q.probability));
        if let Some(c) = q.conditional {
            out.push_str(&format!("P({} | e): {c:.15}\n", q.term));
        }
    }
    out
}

/// `% task: lfi EXAMPLES [-s SEED] [-n N] [--nonormalize]`: the learned parameters in order,
/// then the number of iterations.
fn run_lfi(
    session: &mut Session,
    path: &Path,
    args: &str,
) -> Result<String, Vec<tablog_core::diagnostics::Diagnostic>> {
    let words: Vec<&str> = args.split_whitespace().collect();
    let mut options = tablog_core::lfi::LfiOptions::default();
    let mut i = 1;
    while i < words.len() {
        match words[i] {
            "-s" => options.seed = words[i + 1].parse().expect("seed"),
            "-n" => options.max_iter = words[i + 1].parse().expect("iterations"),
            "--nonormalize" => {
                options.normalize = false;
                i -= 1;
            }
            other => panic!("unknown lfi option {other}"),
        }
        i += 2;
    }
    let examples_path = path.parent().expect("case in a directory").join(words[0]);
    let examples = tablog_core::lfi::examples::read(session, &examples_path)?;
    let learned =
        tablog_core::lfi::learn(session, tablog_core::source::FileId(0), &examples, &options)?;
    let mut out = String::from("----- PARAMETERS\n");
    for (name, value) in learned.named() {
        out.push_str(&format!("{name}: {value:.15}\n"));
    }
    out.push_str(&format!("ITERATIONS: {}\n", learned.iterations));
    Ok(out)
}

/// Runs one case and renders its result in the golden format.
fn run_case(path: &Path) -> String {
    let mut session = tablog::session();
    let options = RunOptions::default();
    let task = task_of(path);
    let loaded = session.load_file(path);
    let result = loaded.and_then(|()| match task.as_str() {
        "dt" => session
            .decide(&options, DtSearch::Exact)
            .map(|(s, _)| render_strategy(&s)),
        "dt local" => session
            .decide(&options, DtSearch::Local)
            .map(|(s, _)| render_strategy(&s)),
        "map" => session
            .map(&options, MapMode::Joint)
            .map(|(s, _)| render_strategy(&s)),
        "map marginal" => session
            .map(&options, MapMode::Marginal)
            .map(|(s, _)| render_strategy(&s)),
        "prob logspace" => session
            .probabilities(&RunOptions {
                logspace: true,
                ..RunOptions::default()
            })
            .map(|answers| {
                let mut s = String::from("----- LOG QUERIES\n");
                for (a, l) in answers.results.iter().zip(&answers.logs) {
                    s.push_str(&format!("{}: {l:.12}\n", a.term));
                }
                s
            }),
        t if t.starts_with("sample ") => {
            let words: Vec<u64> = t[7..]
                .split_whitespace()
                .map(|w| w.parse().expect("sample N SEED"))
                .collect();
            let sampling = tablog_core::sample::SampleOptions {
                samples: words[0] as usize,
                seed: words[1],
                ..Default::default()
            };
            session.sample(&options, &sampling).map(|(samples, _, _)| {
                let mut s = String::from("----- ESTIMATES\n");
                for a in samples.estimates() {
                    s.push_str(&format!("{}: {:.15}\n", a.term, a.probability));
                }
                s
            })
        }
        "explain" => session
            .explain(&options)
            .map(|(queries, _)| render_explain(&queries)),
        "mpe" => session.mpe(&options).map(|(m, _)| render_mpe(&m)),
        t if t.starts_with("lfi ") => run_lfi(&mut session, path, &t[4..]),
        _ => session.probabilities(&options).map(|answers| {
            let mut s = String::from("----- QUERIES\n");
            for a in &answers.results {
                s.push_str(&format!("{}: {:.15}\n", a.term, a.probability));
            }
            s
        }),
    });
    match result {
        Ok(text) => text,
        Err(diags) => {
            let text = diagnostics::render(&diags, &session.sources, false);
            // Paths differ between machines: keep only the file name.
            let dir = path
                .parent()
                .expect("case in a directory")
                .display()
                .to_string();
            format!(
                "----- ERROR\n{}",
                text.replace(&format!("{dir}/"), "").replace(&dir, ".")
            )
        }
    }
}

fn parse_queries(text: &str) -> Option<Vec<(String, f64)>> {
    let body = [
        "----- QUERIES\n",
        "----- DECISIONS\n",
        "----- PARAMETERS\n",
        "----- MPE\n",
        "----- LOG QUERIES\n",
        "----- ESTIMATES\n",
        "----- PROOFS\n",
    ]
    .iter()
    .find_map(|h| text.strip_prefix(h))?;
    body.lines()
        .map(|l| {
            let (name, value) = l.rsplit_once(": ")?;
            Some((name.to_string(), value.trim().parse().ok()?))
        })
        .collect()
}

fn matches(expected: &str, actual: &str) -> bool {
    if expected.lines().next() != actual.lines().next() {
        return false;
    }
    match (parse_queries(expected), parse_queries(actual)) {
        (Some(e), Some(a)) => {
            e.len() == a.len()
                && e.iter()
                    .zip(&a)
                    .all(|((n1, p1), (n2, p2))| n1 == n2 && (p1 - p2).abs() <= TOLERANCE)
        }
        _ => expected == actual,
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let mut all = Vec::new();
    cases(&root, &mut all);
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    // Under CI the expected files are only read: a missing one is a failure, not a blessing.
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    if ci && update {
        eprintln!("UPDATE_GOLDEN is refused under CI=true: bless locally and commit the files");
        std::process::exit(1);
    }
    let (mut passed, mut failed) = (0, 0);
    for path in all {
        let name = path
            .strip_prefix(&root)
            .expect("under root")
            .display()
            .to_string();
        if filter.as_ref().is_some_and(|f| !name.contains(f.as_str())) {
            continue;
        }
        let expected_path = path.with_extension("expected");
        // A large stack, as in the CLI, for deeply recursive programs.
        let p = path.clone();
        let actual = std::thread::Builder::new()
            .stack_size(1 << 30)
            .spawn(move || run_case(&p))
            .expect("spawn")
            .join()
            .unwrap_or_else(|_| PANIC.to_string());
        let panicked = actual.contains(PANIC);
        let expected = std::fs::read_to_string(&expected_path).ok();
        match expected {
            Some(e) if !panicked && matches(&e, &actual) => {
                println!("test golden::{name} ... ok");
                passed += 1;
            }
            _ if panicked => {
                println!("test golden::{name} ... FAILED (panicked; a panic is never blessed)");
                failed += 1;
            }
            None if ci => {
                println!(
                    "test golden::{name} ... FAILED (no {}: under CI=true a missing expected \
                     file fails; bless locally with UPDATE_GOLDEN=1 and commit it)\n--- actual\n{actual}",
                    expected_path.display()
                );
                failed += 1;
            }
            missing if update || missing.is_none() => {
                std::fs::write(&expected_path, &actual).expect("write expected");
                println!("test golden::{name} ... blessed");
                passed += 1;
            }
            Some(e) => {
                println!("test golden::{name} ... FAILED\n--- expected\n{e}--- actual\n{actual}");
                failed += 1;
            }
            None => unreachable!("handled above"),
        }
    }
    println!("\ntest result: {}. {passed} passed; {failed} failed; 0 ignored; 0 measured; 0 filtered out\n", if failed == 0 { "ok" } else { "FAILED" });
    if failed > 0 {
        std::process::exit(1);
    }
}
