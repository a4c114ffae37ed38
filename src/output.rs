//! Result printers: ProbLog's text format, JSON, and ProbLog's `--format prolog`.

use crate::session::Answers;

/// `%.8g`, as ProbLog prints probabilities.
fn probability_text(p: f64) -> String {
    crate::ir::pretty::format_g(p, 8)
}

/// ProbLog's default layout: names right-aligned, a colon, a tab, the value.
pub fn text(answers: &Answers) -> String {
    let width = answers.results.iter().map(|(n, _)| n.chars().count()).max().unwrap_or(0);
    let mut out = String::new();
    for (name, p) in &answers.results {
        let pad = width - name.chars().count();
        out.push_str(&" ".repeat(pad));
        out.push_str(name);
        out.push_str(":\t");
        out.push_str(&format!("{:<10}", probability_text(*p)));
        out.push('\n');
    }
    out
}

pub fn json(answers: &Answers) -> String {
    let items: Vec<serde_json::Value> = answers
        .results
        .iter()
        .map(|(n, p)| serde_json::json!({ "query": n, "probability": p }))
        .collect();
    let mut s = serde_json::to_string_pretty(&serde_json::json!({ "results": items })).expect("JSON of plain values");
    s.push('\n');
    s
}

/// `problog_result(name, value).` lines with full precision.
pub fn prolog(answers: &Answers) -> String {
    answers.results.iter().map(|(n, p)| format!("problog_result({n}, {p:?}).\n")).collect()
}
