//! `?- Goal.` → one line per answer: `goal instance: probability`, plus the variable
//! bindings of deterministic answers.
//!
//! A query is answered on a copy of the committed session: the program's own `query/1`
//! facts are dropped, the `:evidence` atoms are added, and the typed goal becomes one helper
//! clause and its query,
//!
//! ```text
//! '$repl_q'(Goal, V1, ..., Vn) :- tt_act(A1), ..., tt_act(Ak), Goal.
//! query('$repl_q'(Goal, V1, ..., Vn)).
//! ```
//!
//! where `V1..Vn` are the goal's named variables (not `_X`) and `A1..Ak` the tabletop actions
//! done with `:do` (each grounding replays the timeline from the scene). The clauses are
//! lowered from the parsed input itself, so diagnostics point into the typed line.

use super::settings::Format;
use super::Repl;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::pretty::format_g;
use crate::ir::symbol::sym;
use crate::ir::term::PredKey;
use crate::lower;
use crate::output;
use crate::session::Session;
use crate::source::{FileId, Span};
use crate::syntax::{self, ast};
use std::sync::atomic::Ordering;

const HELPER: &str = "$repl_q";

/// A session ready to answer one goal, with the goal's variable names.
pub struct Prepared {
    pub session: Session,
    pub vars: Vec<String>,
}

/// Runs a `?- Goal.` input and formats its answers.
pub fn run(repl: &mut Repl, input: &str) -> String {
    let prepared = match prepare(repl, input) {
        Ok(p) => p,
        Err(text) => return text,
    };
    let Prepared { mut session, vars } = prepared;
    if let Some(flag) = repl.interrupt {
        flag.store(false, Ordering::SeqCst);
    }
    let result = session.probabilities(&repl.options, repl.interrupt);
    let mut out = String::new();
    match result {
        Ok(mut answers) => {
            out.push_str(&answers.output);
            if repl.format == Format::Json {
                for (name, _) in &mut answers.results {
                    *name = goal_text(name);
                }
                out.push_str(&output::json(&answers));
            } else if answers.results.is_empty() {
                out.push_str("false.\n");
            }
            if repl.format == Format::Text {
                for (i, (name, p)) in answers.results.iter().enumerate() {
                    let value = match answers.logs.get(i) {
                        Some(&ln) => output::format_g_ln(ln, 8),
                        None => format_g(*p, 8),
                    };
                    out.push_str(&format_answer(name, &value, *p, &vars));
                }
            }
        }
        Err(diags) => out.push_str(&repl.render(&session, &diags)),
    }
    out.push_str(&repl.timing(&session));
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
                Diagnostic::new(ErrorClass::ParseError, "tablog::repl::one_query", "expected exactly one query `?- Goal.`")
                    .at(span, "this input")
                    .help("type one `?- Goal.` per input; clauses without `?-` are added to the program"),
            );
            return Err(repl.render(&session, &errors));
        }
        (false, _) => return Err(repl.render(&session, &errors)),
    };
    let mut vars = Vec::new();
    collect_vars(&goal, &mut vars);
    let body = match with_actions(&mut session, &repl.actions, goal.clone()) {
        Ok(b) => b,
        Err(diags) => return Err(repl.render(&session, &diags)),
    };
    let span = goal.span;
    let mut args = vec![goal];
    args.extend(vars.iter().map(|v| ast::Term { span, kind: ast::TermKind::Var(v.clone()) }));
    let head = ast::Term { span, kind: ast::TermKind::Compound(HELPER.into(), args) };
    let query = ast::Term { span, kind: ast::TermKind::Compound("query".into(), vec![head.clone()]) };
    session.program.preds.remove(&PredKey { name: sym::QUERY, arity: 1 });
    lower::lower_item(&mut session.program, ast::Item::Clause { head: ast::Head::Plain(head), body: Some(body), span }, &mut errors);
    lower::lower_item(&mut session.program, ast::Item::Clause { head: ast::Head::Plain(query), body: None, span }, &mut errors);
    if !errors.is_empty() {
        return Err(repl.render(&session, &errors));
    }
    Ok(Prepared { session, vars })
}

/// `tt_act(A1), ..., tt_act(Ak), Goal` for the actions done so far.
fn with_actions(session: &mut Session, actions: &[String], goal: ast::Term) -> Result<ast::Term, Vec<Diagnostic>> {
    let mut body = goal;
    for action in actions.iter().rev() {
        let file = session.sources.add("<repl:action>", action.as_str());
        let term = syntax::parse_term(file, action)?;
        let span = body.span;
        let act = ast::Term { span, kind: ast::TermKind::Compound("tt_act".into(), vec![term]) };
        body = ast::Term { span, kind: ast::TermKind::Compound(",".into(), vec![act, body]) };
    }
    Ok(body)
}

/// Named variables in order of first appearance (`_` and `_X` are not reported).
fn collect_vars(t: &ast::Term, out: &mut Vec<String>) {
    match &t.kind {
        ast::TermKind::Var(v) if !v.starts_with('_') && !out.contains(v) => out.push(v.clone()),
        ast::TermKind::Compound(_, args) => args.iter().for_each(|a| collect_vars(a, out)),
        _ => {}
    }
}

/// The goal instance of a helper answer `'$repl_q'(Goal, V1..Vn)` as typed (`name` itself when
/// it is not one).
pub fn goal_text(name: &str) -> String {
    let Ok(term) = syntax::parse_term(FileId(0), name) else {
        // An operator goal the printer leaves unparenthesised (`'$repl_q'(a; b)`).
        let inner = name.strip_prefix("'$repl_q'(").and_then(|r| r.strip_suffix(')'));
        return inner.unwrap_or(name).to_string();
    };
    match term.callable() {
        Some((_, [goal, ..])) => name.get(goal.span.start as usize..goal.span.end as usize).unwrap_or(name).to_string(),
        _ => name.to_string(),
    }
}

/// `goal: value` (`value` is `p` printed), and `  X = a, Y = b` below it when the answer is
/// certain.
fn format_answer(name: &str, value: &str, p: f64, vars: &[String]) -> String {
    let Ok(term) = syntax::parse_term(FileId(0), name) else {
        return format!("{name}: {value}\n");
    };
    let text = |t: &ast::Term| name.get(t.span.start as usize..t.span.end as usize).unwrap_or("?").to_string();
    let Some((_, [goal, values @ ..])) = term.callable() else {
        return format!("{name}: {value}\n");
    };
    let mut out = format!("{}: {value}\n", text(goal));
    if p == 1.0 && !vars.is_empty() {
        let bindings: Vec<String> = vars.iter().zip(values).map(|(v, t)| format!("{v} = {}", text(t))).collect();
        out.push_str(&format!("  {}\n", bindings.join(", ")));
    }
    out
}
