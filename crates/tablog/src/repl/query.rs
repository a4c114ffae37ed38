//! `?- Goal.` → one line per answer: `goal instance: probability`, plus the variable
//! bindings of deterministic answers.
//!
//! A query is answered on a copy of the committed session: the program's own `query/1`
//! facts are dropped, the `:evidence` atoms are added, and the typed goal becomes one helper
//! clause and its query,
//!
//! ```text
//! '$repl_q'(Goal, V1, ..., Vn) :- Goal.
//! query('$repl_q'(Goal, V1, ..., Vn)).
//! ```
//!
//! where `V1..Vn` are the goal's named variables (not `_X`). The tabletop actions done with
//! `:do` are the copy's first evidence (each grounding replays the timeline from the scene;
//! see [`super::actions_first`]), so the goal and the evidence see the world after them. The
//! clauses are lowered from the parsed input itself, so diagnostics point into the typed
//! line. Answered queries are kept in the [`cache`].

use super::settings::Format;
use super::{cache, Repl};
use crate::output;
use tablog_core::diagnostics::{Diagnostic, ErrorClass};
use tablog_core::ir::pretty::format_g;
use tablog_core::ir::symbol::sym;
use tablog_core::ir::term::PredKey;
use tablog_core::session::{Answer, Answers, Exact, RunOptions, Session};
use tablog_core::source::{FileId, Span};
use tablog_core::syntax::{self, ast};
use tablog_core::Term;

const HELPER: &str = "$repl_q";

/// A session ready to answer one goal, with the goal's variable names.
pub struct Prepared {
    pub session: Session,
    pub vars: Vec<String>,
    /// The goal has no variable at all (not even `_`): its one answer is reported whatever
    /// the evidence (a non-ground goal loses the answers the evidence rules out).
    pub ground: bool,
}

/// Runs a `?- Goal.` input and formats its answers: from the [`cache`] when the same goal
/// was answered under the same evidence and actions and no change since can reach it,
/// otherwise grounded and compiled afresh (and kept).
pub fn run(repl: &mut Repl, input: &str) -> String {
    let key = cache::Key {
        kind: "query",
        input: input.trim().to_string(),
        evidence: repl.evidence.clone(),
        actions: repl.actions.clone(),
    };
    if let Some(out) = cached(repl, &key) {
        return out;
    }
    if let Some(out) = with_more_evidence(repl, &key) {
        return out;
    }
    let prepared = match prepare(repl, input) {
        Ok(p) => p,
        Err(text) => return text,
    };
    let Prepared {
        mut session,
        vars,
        ground,
    } = prepared;
    let options = repl.run_options();
    if repl.approx {
        let mut out = approximate(repl, &mut session, &options, &vars);
        out.push_str(&repl.timing(&session));
        return out;
    }
    let result = session.ground(&options).and_then(|(gp, output)| {
        let exact = session.exact(&gp, output.clone(), &options)?;
        Ok((gp, exact, output))
    });
    let mut out = match result {
        // Answered by variable elimination: nothing to keep for the next question.
        Ok((_, Exact::Eliminated(answers), _)) => format_answers(repl.format, answers, &vars),
        Ok((gp, Exact::Circuit(circuit, answers), output)) => {
            let text = format_answers(repl.format, answers, &vars);
            if repl.cache.enabled {
                let deps = repl.cache.deps(
                    &repl.session.program,
                    &session.program,
                    &[HELPER, "query", "evidence"],
                );
                repl.cache.insert(
                    key,
                    cache::Entry {
                        gp,
                        circuit: *circuit,
                        output,
                        vars,
                        ground,
                        deps,
                    },
                );
            }
            text
        }
        Err(diags) => repl.render(&session, &diags),
    };
    out.push_str(&repl.timing(&session));
    out
}

/// `:set approx on`: exact answers if the compilation finishes in half the time budget, else
/// `goal: [lower, upper]` bounds from the rest of it (not kept in the cache).
fn approximate(
    repl: &Repl,
    session: &mut Session,
    options: &RunOptions,
    vars: &[String],
) -> String {
    use tablog_core::session::Outcome;
    let search = tablog_core::bounds::BoundsOptions {
        gap: 1e-3,
        ..Default::default()
    };
    let outcome = match session.probabilities_or_bounds(options, &search, 0.5) {
        Ok(Outcome::Exact(answers)) => return format_answers(repl.format, answers, vars),
        Ok(outcome) => outcome,
        Err(diags) => return repl.render(session, &diags),
    };
    let results = outcome.bounds();
    let mut out = outcome.output().to_string();
    out.push_str(&output::outcome_note(&outcome));
    out.push('\n');
    if repl.format == Format::Json {
        out.push_str(&output::bounds_json_named(&results, &|b| {
            goal_text(&b.term)
        }));
    } else {
        for b in &results {
            out.push_str(&format!(
                "{}: {}\n",
                goal_text(&b.term),
                output::interval_text(b)
            ));
        }
    }
    out
}

/// The answers of a kept entry, formatted; `None` on an evaluation error, which the fresh path
/// renders (it has the sources).
fn evaluate_entry(entry: &cache::Entry, options: &RunOptions, format: Format) -> Option<String> {
    let answers =
        tablog_core::session::answers(&entry.gp, &entry.circuit, entry.output.clone(), options)
            .ok()?;
    Some(format_answers(format, answers, &entry.vars))
}

/// The reply from a kept entry (only the evaluation sweep runs), or `None`.
fn cached(repl: &mut Repl, key: &cache::Key) -> Option<String> {
    let entry = repl.cache.get(key)?;
    let start = std::time::Instant::now();
    let out = evaluate_entry(entry, &repl.options, repl.format)?;
    Some(kept_reply(
        repl,
        out,
        start,
        "the ground program and circuit of this query",
    ))
}

/// `answered` (from a kept entry, evaluated since `start`) as the reply: the sources are
/// named as a fresh run would name them (`prepare` names the evidence and the input), so
/// later diagnostics read the same, and `:time on` says what was `reused`.
fn kept_reply(
    repl: &mut Repl,
    mut answered: String,
    start: std::time::Instant,
    reused: &str,
) -> String {
    let elapsed = start.elapsed();
    if !repl.evidence.is_empty() {
        repl.next_source_name();
    }
    repl.next_source_name();
    if repl.time {
        answered.push_str(&format!(
            "% reused: {reused}\n% evaluate: {:.6} s\n",
            elapsed.as_secs_f64()
        ));
        answered.push_str(&repl.total());
    }
    answered
}

/// The reply from the entry of the same goal under fewer `:evidence` atoms, when the newer
/// atoms can be conjoined into its circuit ([`Session::conjoin_evidence`]): the evidence root
/// grows by one BDD conjunction per atom and only the evaluation sweep runs. Only for a
/// ground goal (evidence can rule out answers of a non-ground one, see
/// `ground::evidence_propagation`) whose grounding printed nothing (a fresh run could print
/// in another order). `None` (the entry is put back) sends the query down the fresh path, as
/// does an evaluation error (inconsistent evidence: the fresh path renders it with its
/// sources).
fn with_more_evidence(repl: &mut Repl, key: &cache::Key) -> Option<String> {
    let (old_key, mut entry) = repl.cache.take_prefix(key)?;
    let start = std::time::Instant::now();
    let added = evidence_terms(&key.evidence[old_key.evidence.len()..]);
    let extended = entry.output.is_empty()
        && entry.ground
        && added.is_some_and(|added| {
            Session::conjoin_evidence(&mut entry.gp, &mut entry.circuit, &added)
        });
    if !extended {
        repl.cache.insert(old_key, entry);
        return None;
    }
    let out = evaluate_entry(&entry, &repl.options, repl.format)?;
    repl.cache.insert(key.clone(), entry);
    repl.cache.extended += 1;
    Some(kept_reply(
        repl,
        out,
        start,
        "the circuit of this query, the new evidence conjoined",
    ))
}

/// The typed `:evidence` atoms as terms, read as a fresh run reads them (the argument of
/// `evidence(Atom, Value)`); `None` if one does not read so.
fn evidence_terms(typed: &[(String, bool)]) -> Option<Vec<(Term, bool)>> {
    typed
        .iter()
        .map(|(atom, value)| {
            let wrapped = syntax::parse_term(FileId(0), &format!("evidence({atom}, true)")).ok()?;
            match wrapped.callable() {
                Some(("evidence", [t, _])) => Some((Term::from_ast(t), *value)),
                _ => None,
            }
        })
        .collect()
}

/// The printed answers: one `goal: p` line each (bindings below certain answers), or JSON.
fn format_answers(format: Format, answers: Answers, vars: &[String]) -> String {
    let mut out = String::new();
    out.push_str(&answers.output);
    if format == Format::Json {
        out.push_str(&output::json_named(&answers, &|a| goal_text(&a.term)));
    } else if answers.results.is_empty() {
        out.push_str("false.\n");
    }
    if format == Format::Text {
        for (i, answer) in answers.results.iter().enumerate() {
            let value = match answers.logs.get(i) {
                Some(&ln) => output::format_g_ln(ln, 8),
                None => format_g(answer.probability, 8),
            };
            out.push_str(&format_answer(answer, &value, vars));
        }
    }
    out
}

/// Builds the copy of the session that answers the `?- Goal.` in `input`; `Err` holds the
/// rendered diagnostics.
pub fn prepare(repl: &mut Repl, input: &str) -> Result<Prepared, String> {
    let mut session = match repl.with_evidence() {
        Ok(s) => s,
        Err(failed) => return Err(repl.render(&failed.0, &failed.1)),
    };
    let name = repl.next_source_name();
    let file = session.sources.add(name, input);
    let (parsed, mut errors) = syntax::parse(file, input);
    let goal = match (errors.is_empty(), parsed.items.as_slice()) {
        (true, [ast::Item::Directive { goal, .. }]) => goal.clone(),
        (true, _) => {
            let span = Span::new(file, 0, input.trim_end().len());
            errors.push(
                Diagnostic::new(
                    ErrorClass::ParseError,
                    "tablog::repl::one_query",
                    "expected exactly one query `?- Goal.`",
                )
                .at(span, "this input")
                .help(
                    "type one `?- Goal.` per input; clauses without `?-` are added to the program",
                ),
            );
            return Err(repl.render(&session, &errors));
        }
        (false, _) => return Err(repl.render(&session, &errors)),
    };
    let mut vars = Vec::new();
    collect_vars(&goal, &mut vars);
    let ground = !has_var(&goal);
    let body = goal.clone();
    let span = goal.span;
    let mut args = vec![goal];
    args.extend(vars.iter().map(|v| ast::Term {
        span,
        kind: ast::TermKind::Var(v.clone()),
    }));
    let head = ast::Term {
        span,
        kind: ast::TermKind::Compound(HELPER.into(), args),
    };
    let query = ast::Term {
        span,
        kind: ast::TermKind::Compound("query".into(), vec![head.clone()]),
    };
    session.program.preds.remove(&PredKey {
        name: sym::QUERY,
        arity: 1,
    });
    session.lower_item(
        ast::Item::Clause {
            head: ast::Head::Plain(head),
            body: Some(body),
            span,
        },
        &mut errors,
    );
    session.lower_item(
        ast::Item::Clause {
            head: ast::Head::Plain(query),
            body: None,
            span,
        },
        &mut errors,
    );
    if !errors.is_empty() {
        return Err(repl.render(&session, &errors));
    }
    Ok(Prepared {
        session,
        vars,
        ground,
    })
}

/// Whether a variable (named or not) occurs in `t`.
fn has_var(t: &ast::Term) -> bool {
    match &t.kind {
        ast::TermKind::Var(_) => true,
        ast::TermKind::Compound(_, args) => args.iter().any(has_var),
        _ => false,
    }
}

/// Named variables in order of first appearance (`_` and `_X` are not reported).
fn collect_vars(t: &ast::Term, out: &mut Vec<String>) {
    match &t.kind {
        ast::TermKind::Var(v) if !v.starts_with('_') && !out.contains(v) => out.push(v.clone()),
        ast::TermKind::Compound(_, args) => args.iter().for_each(|a| collect_vars(a, out)),
        _ => {}
    }
}

/// The goal instance of a helper answer `'$repl_q'(Goal, V1..Vn)` as typed (the answer
/// itself when it is not one).
pub fn goal_text(answer: &Term) -> String {
    match helper_args(answer) {
        Some([goal, ..]) => goal.argument_text(),
        _ => answer.to_string(),
    }
}

/// The arguments `Goal, V1..Vn` of a helper answer.
fn helper_args(answer: &Term) -> Option<&[Term]> {
    match answer.functor() {
        Some((HELPER, n)) if n > 0 => Some(answer.args()),
        _ => None,
    }
}

/// `goal: value` (`value` is the probability printed), and `  X = a, Y = b` below it when the
/// answer is certain: the values of the goal's variables are the helper answer's arguments.
fn format_answer(answer: &Answer, value: &str, vars: &[String]) -> String {
    let Some([goal, values @ ..]) = helper_args(&answer.term) else {
        return format!("{}: {value}\n", answer.term);
    };
    let mut out = format!("{}: {value}\n", goal.argument_text());
    if answer.probability == 1.0 && !vars.is_empty() {
        let bindings = bindings(vars, values);
        if !bindings.is_empty() {
            out.push_str(&format!("  {}\n", bindings.join(", ")));
        }
    }
    out
}

/// `X = value` for each of the goal's variables, as SWI-Prolog's toplevel writes them: a
/// variable left free is named by the first goal variable that has it as its value (`?- X =
/// f(Y, Z, Y).` gives `X = f(Y, Z, Y)`, not `Y = X4`), one that no goal variable names is
/// `_A`, `_B`, ..., a variable that stays itself is not listed, and one that is another's
/// reads `X = Y`.
fn bindings(vars: &[String], values: &[Term]) -> Vec<String> {
    let mut names: std::collections::HashMap<&str, String> = Default::default();
    for (v, t) in vars.iter().zip(values) {
        if let Term::Var(x) = t {
            names.entry(x.as_str()).or_insert_with(|| v.clone());
        }
    }
    let mut fresh = 0usize;
    let mut out = Vec::new();
    for (v, t) in vars.iter().zip(values) {
        if let Term::Var(x) = t {
            // Free: itself (not listed), or the same as an earlier variable (`X = Y`).
            if let Some(first) = names.get(x.as_str()).filter(|first| *first != v) {
                out.push(format!("{first} = {v}"));
            }
            continue;
        }
        let shown = rename_vars(t, &mut names, &mut fresh);
        out.push(format!("{v} = {}", shown.binding_text()));
    }
    out
}

/// `t` with its variables renamed by `names`, adding `_A`, `_B`, ... for the unnamed ones.
fn rename_vars<'t>(
    t: &'t Term,
    names: &mut std::collections::HashMap<&'t str, String>,
    fresh: &mut usize,
) -> Term {
    match t {
        Term::Var(x) => Term::Var(
            names
                .entry(x.as_str())
                .or_insert_with(|| {
                    let k = *fresh;
                    *fresh += 1;
                    anonymous_name(k)
                })
                .clone(),
        ),
        Term::Compound(f, args) if !t.is_ground() => Term::Compound(
            f.clone(),
            args.iter().map(|a| rename_vars(a, names, fresh)).collect(),
        ),
        _ => t.clone(),
    }
}

/// `_A` ... `_Z`, then `_A1` ... (SWI-Prolog's names for a toplevel's fresh variables).
fn anonymous_name(k: usize) -> String {
    let letter = char::from(b'A' + (k % 26) as u8);
    match k / 26 {
        0 => format!("_{letter}"),
        n => format!("_{letter}{n}"),
    }
}
