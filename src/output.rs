//! Result printers: ProbLog's text format, JSON, and ProbLog's `--format prolog`.

use crate::dt::Strategy;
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

/// `problog dt` / `problog map` layout: one `name:<TAB>0|1` line per decision (names
/// right-aligned, sorted), then `SCORE: value` with the value as Python prints a float.
pub fn strategy_text(s: &Strategy) -> String {
    let width = s.choices.iter().map(|(n, _)| n.chars().count()).max().unwrap_or(0);
    let mut out = String::new();
    for (name, v) in &s.choices {
        out.push_str(&" ".repeat(width - name.chars().count()));
        out.push_str(name);
        out.push_str(if *v { ":\t1 \n" } else { ":\t0 \n" });
    }
    if s.choices.is_empty() {
        out.push('\n');
    }
    out.push_str(&format!("SCORE: {}\n", crate::ir::pretty::format_float(s.score)));
    out
}

pub fn strategy_json(s: &Strategy) -> String {
    let choices: Vec<serde_json::Value> = s.choices.iter().map(|(n, v)| serde_json::json!({ "decision": n, "value": u8::from(*v) })).collect();
    let mut text = serde_json::to_string_pretty(&serde_json::json!({ "choices": choices, "score": s.score, "exact": s.exact }))
        .expect("JSON of plain values");
    text.push('\n');
    text
}
