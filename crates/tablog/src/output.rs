//! Result printers: ProbLog's text format, JSON, and ProbLog's `--format prolog`.

use tablog_core::dt::Strategy;
use tablog_core::explain::QueryProofs;
use tablog_core::lfi::Learned;
use tablog_core::mpe::Mpe;
use tablog_core::sample::Samples;
use tablog_core::session::{Answer, Answers};
use tablog_core::{Literal, Term};

/// `%.{prec}g` of `e^ln_x`, also where `e^ln_x` underflows f64 (`8.7098098e-603`): the
/// mantissa and the decimal exponent come from the logarithm.
pub fn format_g_ln(ln_x: f64, prec: usize) -> String {
    if ln_x > -700.0 || !ln_x.is_finite() {
        return tablog_core::ir::pretty::format_g(ln_x.exp(), prec);
    }
    let log10 = ln_x / std::f64::consts::LN_10;
    let mut e = log10.floor();
    let mut m = 10f64.powf(log10 - e);
    if format!("{:.*}", prec.saturating_sub(1), m).starts_with("10") {
        m /= 10.0;
        e += 1.0;
    }
    let mantissa = format!("{:.*}", prec.saturating_sub(1), m);
    let mantissa = if mantissa.contains('.') {
        mantissa.trim_end_matches('0').trim_end_matches('.')
    } else {
        &mantissa
    };
    format!("{mantissa}e-{:02}", -(e as i64))
}

/// The printed value of result `i`: from its logarithm when evaluated in log space.
fn result_text(answers: &Answers, i: usize, prec: usize) -> String {
    match answers.logs.get(i) {
        Some(&l) => format_g_ln(l, prec),
        None => tablog_core::ir::pretty::format_g(answers.results[i].probability, prec),
    }
}

/// ProbLog's default layout: names right-aligned, a colon, a tab, the value.
pub fn text(answers: &Answers) -> String {
    aligned(
        answers
            .results
            .iter()
            .enumerate()
            .map(|(i, a)| (a.name(), result_text(answers, i, 8)))
            .collect(),
    )
}

/// `name:<TAB>value` lines, the names right-aligned, the values padded to 10 characters.
fn aligned(rows: Vec<(String, String)>) -> String {
    let width = rows
        .iter()
        .map(|(n, _)| n.chars().count())
        .max()
        .unwrap_or(0);
    let mut out = String::new();
    for (name, value) in rows {
        let pad = width - name.chars().count();
        out.push_str(&" ".repeat(pad));
        out.push_str(&name);
        out.push_str(":\t");
        out.push_str(&format!("{value:<10}"));
        out.push('\n');
    }
    out
}

pub fn json(answers: &Answers) -> String {
    json_named(answers, &Answer::name)
}

/// [`json`] with each answer's `query` text given by `name` (the REPL names its goal).
pub fn json_named(answers: &Answers, name: &dyn Fn(&Answer) -> String) -> String {
    let items: Vec<serde_json::Value> = answers
        .results
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let (n, p) = (name(a), a.probability);
            match answers.logs.get(i) {
                Some(l) => {
                    serde_json::json!({ "query": n, "probability": p, "log_probability": l })
                }
                None => serde_json::json!({ "query": n, "probability": p }),
            }
        })
        .collect();
    let mut s = serde_json::to_string_pretty(&serde_json::json!({ "results": items }))
        .expect("JSON of plain values");
    s.push('\n');
    s
}

/// `problog_result(name, value).` lines with full precision.
pub fn prolog(answers: &Answers) -> String {
    let value = |i: usize, p: f64| match answers.logs.get(i) {
        Some(&l) if p == 0.0 && l > f64::NEG_INFINITY => format_g_ln(l, 17),
        _ => format!("{p:?}"),
    };
    answers
        .results
        .iter()
        .enumerate()
        .map(|(i, a)| format!("problog_result({}, {}).\n", a.term, value(i, a.probability)))
        .collect()
}

/// `problog dt` / `problog map` layout: one `name:<TAB>0|1` line per decision (names
/// right-aligned, sorted), then `SCORE: value` with the value as Python prints a float.
pub fn strategy_text(s: &Strategy) -> String {
    let names: Vec<String> = s.choices.iter().map(|c| c.term.to_string()).collect();
    let width = names.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    let mut out = String::new();
    for (name, c) in names.iter().zip(&s.choices) {
        out.push_str(&" ".repeat(width - name.chars().count()));
        out.push_str(name);
        out.push_str(if c.value { ":\t1 \n" } else { ":\t0 \n" });
    }
    if s.choices.is_empty() {
        out.push('\n');
    }
    out.push_str(&format!(
        "SCORE: {}\n",
        tablog_core::ir::pretty::format_float(s.score)
    ));
    out
}

pub fn strategy_json(s: &Strategy) -> String {
    let choices: Vec<serde_json::Value> = s
        .choices
        .iter()
        .map(|c| serde_json::json!({ "decision": c.term.to_string(), "value": u8::from(c.value) }))
        .collect();
    let mut value = serde_json::json!({ "choices": choices, "score": s.score, "exact": s.exact });
    if let Some(u) = s.upper_bound {
        value["upper_bound"] = serde_json::json!(u);
    }
    let mut text = serde_json::to_string_pretty(&value).expect("JSON of plain values");
    text.push('\n');
    text
}

/// The stderr note of a strategy search the time budget cut (empty when it was not).
pub fn strategy_note(s: &Strategy) -> String {
    match s.upper_bound {
        Some(u) => format!(
            "% the exact strategy search ran out of time (`--timeout`): the strategy below is the best found (expected utility {}); the optimum is at most {u}\n",
            s.score
        ),
        None => String::new(),
    }
}

/// Python's `round(x, 8)` as `problog lfi` prints weights.
fn round8(x: f64) -> String {
    let r: f64 = format!("{x:.8}").parse().unwrap_or(x);
    tablog_core::ir::pretty::format_float(r)
}

/// `problog lfi`'s result line: `log-likelihood [weights] [parameter names] iterations`.
pub fn learned_text(l: &Learned) -> String {
    let named = l.named();
    let weights: Vec<String> = named.iter().map(|(_, w)| round8(*w)).collect();
    let names: Vec<&str> = named.iter().map(|(n, _)| n.as_str()).collect();
    format!(
        "{} [{}] [{}] {}\n",
        tablog_core::ir::pretty::format_float(l.log_likelihood),
        weights.join(", "),
        names.join(", "),
        l.iterations
    )
}

pub fn learned_json(l: &Learned) -> String {
    let params: Vec<serde_json::Value> = l
        .named()
        .into_iter()
        .map(|(n, w)| serde_json::json!({ "parameter": n, "value": w }))
        .collect();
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
    let signed = |l: &Literal| format!("{l}\n");
    let mut out: String = m.queries.iter().map(signed).collect();
    if full || m.queries.is_empty() {
        out.extend(
            m.choices
                .iter()
                .filter(|c| !m.queries.iter().any(|q| q.term == c.term))
                .map(signed),
        );
    }
    out.push_str(&format!(
        "% Probability: {}\n",
        format_g_ln(m.log_probability, 10)
    ));
    out
}

pub fn mpe_json(m: &Mpe) -> String {
    let atoms = |v: &[Literal]| -> Vec<serde_json::Value> {
        v.iter()
            .map(|l| serde_json::json!({ "atom": l.term.to_string(), "value": l.value }))
            .collect()
    };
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

/// How `tablog sample` prints a world (`problog sample`'s options).
#[derive(Clone, Copy, Debug, Default)]
pub struct SampleLayout {
    /// Also the sampled probabilistic choices, signed.
    pub with_facts: bool,
    /// `% Probability: p` of the drawn choices.
    pub with_probability: bool,
    /// One world per line.
    pub oneline: bool,
    /// `evidence(q).` / `evidence(\+q).` lines, false queries included.
    pub as_evidence: bool,
}

/// `problog sample`'s layout: per world the true queries as `q.` (and the choices with
/// `with_facts`), worlds separated by a `----------------` line.
pub fn samples_text(s: &Samples, choice_names: &[Term], layout: SampleLayout) -> String {
    let line = |name: &Term, v: bool| match (layout.as_evidence, v) {
        (false, true) => Some(format!("{name}.")),
        (false, false) => None,
        (true, true) => Some(format!("evidence({name}).")),
        (true, false) => Some(format!("evidence(\\+{name}).")),
    };
    let mut out = String::new();
    for (i, w) in s.worlds.iter().enumerate() {
        if i > 0 && !layout.oneline {
            out.push_str("----------------\n");
        }
        let mut lines: Vec<String> = s
            .queries
            .iter()
            .zip(&w.queries)
            .filter_map(|(q, &v)| line(q, v))
            .collect();
        if layout.with_facts {
            for (name, &v) in choice_names.iter().zip(&w.choices) {
                lines.push(match (layout.as_evidence, v) {
                    (false, false) => format!("\\+{name}."),
                    _ => line(name, v).expect("a true or evidence line"),
                });
            }
        }
        let mut seen = std::collections::HashSet::new();
        lines.retain(|l| seen.insert(l.clone()));
        if layout.with_probability {
            lines.push(format!(
                "% Probability: {}",
                tablog_core::ir::pretty::format_g(w.probability, 8)
            ));
        }
        out.push_str(&lines.join(if layout.oneline { " " } else { "\n" }));
        out.push('\n');
    }
    out
}

/// `problog sample --estimate`'s layout: a header with the number of samples, then the
/// estimates as `problog` prints probabilities, each followed by its standard error and 95%
/// interval.
pub fn estimates_text(s: &Samples, seconds: f64) -> String {
    let estimates = s.estimates_with_errors();
    let rows = estimates
        .iter()
        .map(|e| {
            let p = tablog_core::ir::pretty::format_g(e.answer.probability, 8);
            let (lo, hi) = e.interval;
            (
                e.answer.name(),
                format!("{p:<10} ± {:.4} [{lo:.4}, {hi:.4}]", e.std_error),
            )
        })
        .collect();
    let how = match s.method {
        tablog_core::sample::Method::Rejection => String::new(),
        m => format!(", {}", m.name()),
    };
    format!(
        "% Probability estimate after {} samples ({:.4} samples/second{how}; ± standard error [95% interval]):\n{}",
        s.accepted,
        s.accepted as f64 / seconds.max(1e-9),
        aligned(rows)
    )
}

/// `sample --estimate --format json`: `[{"query", "probability", "std_error", "interval",
/// "effective_samples"}]`.
pub fn estimates_json(s: &Samples) -> String {
    let items: Vec<serde_json::Value> = s
        .estimates_with_errors()
        .iter()
        .map(|e| {
            serde_json::json!({
                "query": e.answer.name(),
                "probability": e.answer.probability,
                "std_error": e.std_error,
                "interval": [e.interval.0, e.interval.1],
                "effective_samples": e.effective_samples,
                "method": s.method.name(),
            })
        })
        .collect();
    format!("{}\n", serde_json::Value::Array(items))
}

/// `problog explain`'s layout without its "Transformed program" section: the proofs of each
/// query with the probability each adds (`% P=`), the queries' probabilities ignoring the
/// evidence, and (tablog's addition) the probabilities given the evidence.
pub fn explain_text(queries: &[QueryProofs]) -> String {
    explain_text_named(queries, &|q| q.term.to_string())
}

/// [`explain_text`] with each query's text given by `name` (the REPL names its goal), the
/// tables sorted by it.
pub fn explain_text_named(
    queries: &[QueryProofs],
    name: &dyn Fn(&QueryProofs) -> String,
) -> String {
    let mut lines: Vec<String> = Vec::new();
    for q in queries {
        let q_name = name(q);
        match &q.proofs {
            None => lines.push(format!("{q_name} :- fail.")),
            Some(proofs) if proofs.is_empty() => lines.push(format!("{q_name} :- fail.")),
            Some(_) if q.certain => lines.push(format!("{q_name} :- true.")),
            Some(proofs) => {
                for p in proofs {
                    let lits: Vec<String> = p.literals.iter().map(|l| l.to_string()).collect();
                    lines.push(format!(
                        "{} :- {}.  % P={}",
                        q_name,
                        lits.join(", "),
                        tablog_core::ir::pretty::format_g(p.added, 8)
                    ));
                }
                lines.push(String::new());
            }
        }
    }
    let table = |values: Vec<(String, f64)>| {
        let mut values = values;
        values.sort_by(|a, b| a.0.cmp(&b.0));
        aligned(
            values
                .into_iter()
                .map(|(n, p)| (n, tablog_core::ir::pretty::format_g(p, 8)))
                .collect(),
        )
    };
    let mut out = format!(
        "Proofs\n------\n{}\n\nProbabilities\n-------------\n",
        lines.join("\n")
    );
    out.push_str(&table(
        queries.iter().map(|q| (name(q), q.probability)).collect(),
    ));
    if queries.iter().any(|q| q.conditional.is_some()) {
        out.push_str("\nProbabilities given the evidence\n--------------------------------\n");
        out.push_str(&table(
            queries
                .iter()
                .map(|q| (name(q), q.conditional.unwrap_or(f64::NAN)))
                .collect(),
        ));
    }
    out
}

pub fn explain_json(queries: &[QueryProofs]) -> String {
    explain_json_named(queries, &|q| q.term.to_string())
}

/// [`explain_json`] with each query's text given by `name`.
pub fn explain_json_named(
    queries: &[QueryProofs],
    name: &dyn Fn(&QueryProofs) -> String,
) -> String {
    let items: Vec<serde_json::Value> = queries
        .iter()
        .map(|q| {
            let proofs: Option<Vec<serde_json::Value>> = q.proofs.as_ref().map(|ps| {
                ps.iter()
                    .map(|p| {
                        let lits: Vec<serde_json::Value> = p.literals.iter().map(|l| serde_json::json!({ "choice": l.term.to_string(), "value": l.value })).collect();
                        serde_json::json!({ "literals": lits, "probability": p.probability, "added": p.added })
                    })
                    .collect()
            });
            serde_json::json!({ "query": name(q), "proofs": proofs, "certain": q.certain, "probability": q.probability, "conditional": q.conditional })
        })
        .collect();
    let mut text = serde_json::to_string_pretty(&serde_json::json!({ "queries": items }))
        .expect("JSON of plain values");
    text.push('\n');
    text
}

/// A bound printed to 8 significant digits, rounded outwards (a lower bound down, an upper
/// one up) so that the printed interval still contains the value.
fn bound_text(x: f64, lower: bool) -> String {
    use tablog_core::ir::pretty::format_g;
    let x = x.clamp(0.0, 1.0);
    let text = format_g(x, 8);
    let printed: f64 = text.parse().unwrap_or(x);
    if (lower && printed <= x) || (!lower && printed >= x) || x == 0.0 {
        return text;
    }
    let step = 10f64.powf(x.abs().log10().floor() - 7.0);
    let moved = if lower {
        printed - step
    } else {
        printed + step
    };
    format_g(moved.clamp(0.0, 1.0), 8)
}

/// `[lower, upper]`, rounded outwards (an exact value once, as ProbLog rounds it).
pub fn interval_text(b: &tablog_core::bounds::QueryBounds) -> String {
    if b.is_exact() {
        let p = tablog_core::ir::pretty::format_g(b.lower, 8);
        format!("[{p}, {p}]")
    } else {
        format!(
            "[{}, {}]",
            bound_text(b.lower, true),
            bound_text(b.upper, false)
        )
    }
}

/// `tablog prob --bounds`: `name:<TAB>[lower, upper]`, names right-aligned.
pub fn bounds_text(results: &[tablog_core::bounds::QueryBounds]) -> String {
    aligned(
        results
            .iter()
            .map(|b| (b.name(), interval_text(b)))
            .collect(),
    )
}

/// `--bounds --format json`: `[{"query", "lower", "upper", "exact"}]`.
pub fn bounds_json(results: &[tablog_core::bounds::QueryBounds]) -> String {
    bounds_json_named(results, &tablog_core::bounds::QueryBounds::name)
}

/// [`bounds_json`] with each `query` text given by `name` (the REPL names its goal).
pub fn bounds_json_named(
    results: &[tablog_core::bounds::QueryBounds],
    name: &dyn Fn(&tablog_core::bounds::QueryBounds) -> String,
) -> String {
    let items: Vec<serde_json::Value> = results
        .iter()
        .map(|b| {
            serde_json::json!({
                "query": name(b),
                "lower": b.lower,
                "upper": b.upper,
                "exact": b.is_exact(),
            })
        })
        .collect();
    format!("{}\n", serde_json::Value::Array(items))
}

/// The stderr note above bounds that stand in for exact answers (empty for exact ones): which
/// budget stopped exact inference, and how far the search got.
pub fn outcome_note(outcome: &tablog_core::session::Outcome) -> String {
    use tablog_core::bounds::Stopped;
    let tablog_core::session::Outcome::Bounds { bounds, why, .. } = outcome else {
        return String::new();
    };
    let reason = why.first().map_or("", |d| d.message.as_str());
    let state = match bounds.stopped {
        None => "the search decided every query: the bounds are exact".to_string(),
        Some(Stopped::Gap) => "every interval is within `--gap`".to_string(),
        Some(Stopped::Time) => {
            "the search used its time (what `--timeout` left; at most a tenth of it unless `--bounds` was asked)".to_string()
        }
        Some(Stopped::Interrupted) => "the search was interrupted".to_string(),
        Some(Stopped::Memory) => "the search ran out of memory (`--max-memory`)".to_string(),
        Some(Stopped::Expansions) => "the search reached its limit of splits".to_string(),
    };
    format!(
        "% exact inference stopped ({reason}); bounds instead, after {} splits of the worlds ({} parts open): {state}",
        bounds.expanded, bounds.open
    )
}

/// One `-v` line of the bounds search.
pub fn bounds_progress_line(p: &tablog_core::bounds::BoundsProgress) -> String {
    let state = if p.finished { "finished" } else { "running" };
    let widest = if p.widest > 0.0 {
        format!("widest interval {:.3e} ({})", p.widest, p.widest_query)
    } else {
        "every interval closed".to_string()
    };
    format!(
        "% bounds {state} {:.2} s: {} splits, {} parts open, {widest}",
        p.elapsed.as_secs_f64(),
        p.expanded,
        p.open
    )
}

#[cfg(test)]
mod tests {
    use super::format_g_ln;

    #[test]
    fn values_below_f64s_range_print_from_their_logarithm() {
        assert_eq!(
            format_g_ln(-2000.0 * std::f64::consts::LN_2, 8),
            "8.7098098e-603"
        );
        assert_eq!(format_g_ln(-1000.0 * std::f64::consts::LN_10, 3), "1e-1000");
        assert_eq!(format_g_ln(0.25f64.ln(), 8), "0.25");
        assert_eq!(format_g_ln(f64::NEG_INFINITY, 8), "0");
    }
}
