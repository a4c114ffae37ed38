//! Result printers: ProbLog's text format, JSON, and ProbLog's `--format prolog`.

use crate::dt::Strategy;
use crate::lfi::Learned;
use crate::mpe::Mpe;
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

/// Python's `round(x, 8)` as `problog lfi` prints weights.
fn round8(x: f64) -> String {
    let r: f64 = format!("{x:.8}").parse().unwrap_or(x);
    crate::ir::pretty::format_float(r)
}

/// `problog lfi`'s result line: `log-likelihood [weights] [parameter names] iterations`.
pub fn learned_text(l: &Learned) -> String {
    let named = l.named();
    let weights: Vec<String> = named.iter().map(|(_, w)| round8(*w)).collect();
    let names: Vec<&str> = named.iter().map(|(n, _)| n.as_str()).collect();
    format!("{} [{}] [{}] {}\n", crate::ir::pretty::format_float(l.log_likelihood), weights.join(", "), names.join(", "), l.iterations)
}

pub fn learned_json(l: &Learned) -> String {
    let params: Vec<serde_json::Value> = l.named().into_iter().map(|(n, w)| serde_json::json!({ "parameter": n, "value": w })).collect();
    let mut text = serde_json::to_string_pretty(&serde_json::json!({
        "log_likelihood": l.log_likelihood,
        "iterations": l.iterations,
        "parameters": params,
    }))
    .expect("JSON of plain values");
    text.push('\n');
    text
}

/// `problog mpe`'s layout: the queries of the most probable world with their sign (every
/// choice when the program has no queries; `full`: the queries and then every choice), then
/// `% Probability: p` as `%.10g`.
pub fn mpe_text(m: &Mpe, full: bool) -> String {
    let signed = |(name, v): &(String, bool)| if *v { format!("{name}\n") } else { format!("\\+{name}\n") };
    let mut out: String = m.queries.iter().map(signed).collect();
    if full || m.queries.is_empty() {
        out.extend(m.choices.iter().filter(|(n, _)| !m.queries.iter().any(|(q, _)| q == n)).map(signed));
    }
    out.push_str(&format!("% Probability: {}\n", crate::ir::pretty::format_g(m.log_probability.exp(), 10)));
    out
}

pub fn mpe_json(m: &Mpe) -> String {
    let atoms = |v: &[(String, bool)]| -> Vec<serde_json::Value> { v.iter().map(|(n, b)| serde_json::json!({ "atom": n, "value": b })).collect() };
    let mut text = serde_json::to_string_pretty(&serde_json::json!({
        "queries": atoms(&m.queries),
        "choices": atoms(&m.choices),
        "probability": m.log_probability.exp(),
        "log_probability": m.log_probability,
    }))
    .expect("JSON of plain values");
    text.push('\n');
    text
}
