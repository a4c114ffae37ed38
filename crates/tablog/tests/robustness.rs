//! Robustness: truncated and garbled versions of every example and golden program must yield
//! results or diagnostics, never a panic or a hang.

mod common;

use tablog_core::session::RunOptions;

/// The cases: every example and golden program.
fn programs() -> Vec<(std::path::PathBuf, String)> {
    common::programs(&["../../examples", "tests/golden"])
}

/// Deterministic variants: prefixes, single-character deletions and substitutions.
fn variants(text: &str) -> Vec<String> {
    let bounds: Vec<usize> = text
        .char_indices()
        .map(|(i, _)| i)
        .chain([text.len()])
        .collect();
    let mut out = Vec::new();
    let step = (bounds.len() / 24).max(1);
    let junk = [
        '(', ')', '.', ',', ':', '-', '\'', '"', '[', '|', '\\', '%', '?', '0', 'X', ';', '/', '*',
    ];
    for (k, &b) in bounds.iter().enumerate().step_by(step) {
        out.push(text[..b].to_string());
        if k + 1 < bounds.len() {
            let next = bounds[k + 1];
            out.push(format!("{}{}", &text[..b], &text[next..]));
            let c = junk[k % junk.len()];
            out.push(format!("{}{}{}", &text[..b], c, &text[next..]));
        }
    }
    out
}

#[test]
fn garbled_programs_never_panic() {
    let mut runs = 0;
    for (path, text) in programs() {
        let dir = path.parent().expect("parent").to_path_buf();
        let vs = variants(&text);
        runs += vs.len();
        // One big-stack thread per program; each variant is caught on its own.
        common::run_each(vs, format!("a variant of {}", path.display()), move |v| {
            let mut session = tablog::session();
            let mut options = RunOptions::default();
            options.ground.budget.max_seconds = 5.0;
            options.compile.max_nodes = 1_000_000;
            let result = session
                .load_source("garbled.pl", v, &dir)
                .and_then(|()| session.probabilities(&options).map(|_| ()));
            // Rendering is part of never panicking (a long line once broke the renderer).
            if let Err(diags) = result {
                let text = tablog_core::diagnostics::render(&diags, &session.sources, false);
                assert!(!text.is_empty());
            }
        });
    }
    assert!(runs > 1000, "only {runs} variants ran");
}

/// `mpe`, `explain` and `sample` on every example and golden program (and on their first
/// garbled variants): results or diagnostics, never a panic.
#[test]
fn inference_tasks_never_panic() {
    for (path, text) in programs() {
        let dir = path.parent().expect("parent").to_path_buf();
        let mut inputs = vec![text.clone()];
        inputs.extend(variants(&text).into_iter().step_by(7).take(6));
        common::run_each(inputs, path.display().to_string(), move |v| {
            let mut options = RunOptions::default();
            options.ground.budget.max_seconds = 5.0;
            options.compile.max_nodes = 1_000_000;
            let sampling = tablog_core::sample::SampleOptions {
                samples: 20,
                max_rejections: 2000,
                ..Default::default()
            };
            let mut session = tablog::session();
            let render = |session: &tablog_core::session::Session, diags: Vec<_>| {
                tablog_core::diagnostics::render(&diags, &session.sources, false)
            };
            match session.load_source("input.pl", v, &dir) {
                Ok(()) => {
                    if let Err(d) = session.clone().mpe(&options) {
                        render(&session, d);
                    }
                    if let Err(d) = session.clone().explain(&options) {
                        render(&session, d);
                    }
                    if let Err(d) = session.clone().sample(&options, &sampling) {
                        render(&session, d);
                    }
                }
                Err(d) => {
                    render(&session, d);
                }
            }
        });
    }
}
