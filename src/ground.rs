//! Grounding: [`Program`] → the relevant [`GroundProgram`] for its queries and evidence.
//!
//! Queries and evidence are themselves found by solving `query(Q)`, `evidence(E)` and
//! `evidence(E, V)` (so rules like `query(smokes(X)) :- person(X).` work); each one is then
//! called through the tabled engine, whose tables record the ground program as they fill.

pub mod arith;
pub mod engine;
pub mod ground_program;
pub mod heap;

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::program::Program;
use crate::ir::symbol::sym;
use crate::ir::term::{Cell, PredKey};
use engine::{Budget, Engine, Halt};
use ground_program::{GroundProgram, Lit, Target};
use heap::KeyId;
use std::sync::atomic::AtomicBool;

#[derive(Clone, Debug, Default)]
pub struct GroundOptions {
    pub budget: Budget,
    /// Nested inference for `subquery/2,3` (the session passes compile + evaluate).
    pub evaluator: Option<engine::Evaluator>,
}

/// Grounds the program for its queries and evidence.
pub fn ground(program: &Program, options: &GroundOptions, interrupt: Option<&AtomicBool>) -> Result<(GroundProgram, String), Vec<Diagnostic>> {
    let mut engine = Engine::new(program);
    engine.budget = options.budget.clone();
    engine.evaluator = options.evaluator;
    engine.interrupt = interrupt;
    match ground_all(&mut engine) {
        Ok(()) => {
            let mut gp = std::mem::take(&mut engine.gp);
            gp.keys = std::mem::take(&mut engine.keys);
            gp.interner = std::mem::take(&mut engine.interner);
            Ok((gp, std::mem::take(&mut engine.output)))
        }
        Err(Halt::Error(d)) => Err(vec![*d]),
        Err(Halt::Commit(_)) => unreachable!("commits are caught by the construct that raised them"),
    }
}

/// A query or evidence request found in the program: the requested term and where it was asked.
struct Request {
    term: KeyId,
    value: Option<bool>,
    span: crate::source::Span,
}

fn collect(engine: &mut Engine, name: crate::ir::symbol::Sym, arity: u32) -> Result<Vec<Request>, Halt> {
    let pred = PredKey { name, arity };
    let mut out = Vec::new();
    let prog = engine.prog;
    for &cid in prog.clauses_of(pred) {
        let clause = &prog.clauses[cid as usize];
        engine.goal_span = clause.span;
        let m = engine.heap.mark();
        let base = engine.heap.instantiate(&clause.template, clause.nvars);
        let head = base + clause.head;
        let body = clause.body.map(|b| base + b);
        let true_goal = engine.heap.push(Cell::Atom(sym::TRUE));
        let mut found: Vec<(KeyId, Option<bool>)> = Vec::new();
        let span = clause.span;
        engine.all_solutions(body.unwrap_or(true_goal), &mut |e, lits| {
            if !lits.is_empty() {
                return Err(Halt::Error(Box::new(
                    Diagnostic::new(ErrorClass::UnsupportedFeature, "tablog::ground::probabilistic_query", "the body of a query/evidence rule depends on probabilistic facts")
                        .at(span, "here")
                        .help("query and evidence rules must be deterministic"),
                )));
            }
            let term = e.keys.encode(&e.heap, head + 1);
            let value = if arity == 2 {
                let v = e.heap.deref(head + 2);
                match e.heap.cell(v) {
                    Cell::Atom(sym::TRUE) => Some(true),
                    Cell::Atom(sym::FALSE) | Cell::Atom(sym::FAIL) => Some(false),
                    _ => {
                        let shown = e.show(v);
                        return Err(Halt::Error(Box::new(
                            Diagnostic::new(ErrorClass::InvalidValue, "tablog::ground::evidence_value", format!("evidence value `{shown}` is not `true` or `false`"))
                                .at(span, "here"),
                        )));
                    }
                }
            } else {
                None
            };
            found.push((term, value));
            Ok(())
        })?;
        engine.heap.undo(m);
        out.extend(found.into_iter().map(|(term, value)| Request { term, value, span }));
    }
    Ok(out)
}

fn ground_all(engine: &mut Engine) -> Result<(), Halt> {
    let mut evidence = collect(engine, sym::EVIDENCE, 1)?;
    evidence.extend(collect(engine, sym::EVIDENCE, 2)?);
    let queries = collect(engine, sym::QUERY, 1)?;
    for req in evidence {
        let (targets, value) = ground_request(engine, &req, true)?;
        for t in targets {
            engine.gp.evidence.push((t, value));
        }
    }
    for req in queries {
        let (targets, _) = ground_request(engine, &req, false)?;
        engine.gp.queries.extend(targets);
    }
    Ok(())
}

fn ground_request(engine: &mut Engine, req: &Request, is_evidence: bool) -> Result<(Vec<Target>, bool), Halt> {
    engine.goal_span = req.span;
    engine.clause_stack.clear();
    let m = engine.heap.mark();
    let mut goal = engine.keys.decode(req.term, &mut engine.heap);
    let mut value = req.value.unwrap_or(true);
    // evidence(\+ A) means A is false; query(\+ A) asks for the probability that A is false.
    if let Cell::Functor(f, 1) = engine.heap.cell(engine.heap.deref(goal)) {
        if f == sym::NOT_PROVABLE || f == sym::NOT {
            goal = engine.heap.deref(goal) + 1;
            value = !value;
        }
    }
    let negated_query = !is_evidence && !value;
    if engine.heap.is_var(goal) {
        engine.heap.undo(m);
        return Err(Halt::Error(Box::new(
            Diagnostic::new(ErrorClass::GroundingError, "tablog::ground::var_query", "invalid query: a query or evidence term is an unbound variable")
                .at(req.span, "here"),
        )));
    }
    let request_key = engine.keys.encode(&engine.heap, goal);
    let query_vars = engine.keys.var_count(request_key);
    let answers = engine.answers_of(goal)?;
    engine.heap.undo(m);
    let prefix = if negated_query { "\\+" } else { "" };
    let mut targets = Vec::new();
    for (key, node) in answers {
        let ground = engine.keys.is_ground(key);
        if !ground && (is_evidence || !engine.gp.nodes[node.0 as usize].certain) {
            let shown = engine.keys.show(key, &engine.interner);
            return Err(Halt::Error(Box::new(
                Diagnostic::new(ErrorClass::NonGroundQuery, "tablog::ground::non_ground_query", format!("the query or evidence `{shown}` has a non-ground probabilistic answer"))
                    .at(req.span, "here")
                    .help("query ground atoms, or make sure every answer binds all variables"),
            )));
        }
        let name = format!("{prefix}{}", answer_name(engine, key, query_vars));
        let lit = if negated_query { Lit::neg(node) } else { Lit::pos(node) };
        targets.push(Target { name, lit: Some(lit), span: req.span });
    }
    if targets.is_empty() {
        let name = format!("{prefix}{}", answer_name(engine, request_key, query_vars));
        let lit = if negated_query { Some(Lit::pos(engine.certain_node()?)) } else { None };
        targets.push(Target { name, lit, span: req.span });
    }
    Ok((targets, value))
}

/// Prints an answer as ProbLog does: variables left in it are named `X<n>`, numbered in order
/// of appearance after the query's own variables.
fn answer_name(engine: &Engine, key: KeyId, query_vars: u32) -> String {
    let shown = engine.keys.show(key, &engine.interner);
    if engine.keys.is_ground(key) {
        return shown;
    }
    let mut out = String::with_capacity(shown.len());
    let mut seen: Vec<String> = Vec::new();
    let chars: Vec<char> = shown.chars().collect();
    let mut i = 0;
    let mut quoted = false;
    while i < chars.len() {
        let c = chars[i];
        if c == '\'' {
            quoted = !quoted;
        }
        let boundary = i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        if !quoted && c == '_' && boundary && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()) {
            let mut j = i + 1;
            while j < chars.len() && chars[j].is_ascii_digit() {
                j += 1;
            }
            let var: String = chars[i..j].iter().collect();
            let n = match seen.iter().position(|v| *v == var) {
                Some(p) => p,
                None => {
                    seen.push(var);
                    seen.len() - 1
                }
            };
            out.push_str(&format!("X{}", query_vars as usize + n + 1));
            i = j;
            continue;
        }
        out.push(c);
        i += 1;
    }
    out
}
