//! Grounding: [`Program`] → the relevant [`GroundProgram`] for its queries and evidence.
//!
//! Queries and evidence are themselves found by solving `query(Q)`, `evidence(E)` and
//! `evidence(E, V)` (so rules like `query(smokes(X)) :- person(X).` work) — for DTProbLog,
//! `utility(L, R)` and the `ensure_true` / `ensure_false` constraints; each one is then
//! called through the tabled engine, whose tables record the ground program as they fill.

pub mod bayes_net;
pub mod builtins;
pub mod engine;
pub mod evidence_propagation;
pub mod export;
pub mod ground_program;
pub mod heap;
pub mod problog_names;

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::program::Program;
use crate::ir::symbol::sym;
use crate::ir::term::{Cell, PredKey};
use crate::term::Term;
use builtins::Builtins;
use engine::arith;
use engine::{Budget, Engine, Halt};
use ground_program::{GroundProgram, Lit, Target, Utility};
use heap::KeyId;
use heap::TermRef;
use std::sync::atomic::AtomicBool;

#[derive(Clone, Debug, Default)]
pub struct GroundOptions {
    pub budget: Budget,
    pub task: GroundTask,
    /// Nested inference for `subquery/2,3` (the session passes compile + evaluate).
    pub evaluator: Option<engine::Evaluator>,
    /// Record which tables each table called and the choices it reached
    /// ([`GroundProgram::call_graph`]), as learning needs.
    pub record_calls: bool,
}

/// Which targets the ground program is built for (evidence is always included).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GroundTask {
    /// `query/1` atoms: marginal inference, MAP.
    #[default]
    Marginals,
    /// `utility/2` literals and the `ensure_true` / `ensure_false` constraints: DTProbLog.
    Decisions,
}

/// Grounds the program for its queries and evidence.
pub fn ground(
    program: &Program,
    builtins: &Builtins,
    options: &GroundOptions,
    interrupt: Option<&AtomicBool>,
) -> Result<(GroundProgram, String), Vec<Diagnostic>> {
    let mut engine = Engine::new(program, builtins.clone());
    engine.budget = options.budget.clone();
    engine.evaluator = options.evaluator;
    engine.interrupt = interrupt;
    if options.record_calls {
        engine.call_graph = Some(Default::default());
    }
    match ground_all(&mut engine, options.task) {
        Ok(()) => {
            let mut gp = std::mem::take(&mut engine.gp);
            gp.call_graph = engine.call_graph.take().map(|mut g| {
                g.finish();
                g
            });
            gp.keys = std::mem::take(&mut engine.keys);
            gp.interner = std::mem::take(&mut engine.interner);
            Ok((gp, std::mem::take(&mut engine.output)))
        }
        Err(Halt::Error(d)) => Err(vec![*d]),
        Err(Halt::Commit(_)) => {
            unreachable!("commits are caught by the construct that raised them")
        }
    }
}

/// A query, evidence or utility request found in the program: the requested term, its value
/// (the observed truth value, or the reward) and where it was asked.
struct Request<V> {
    term: KeyId,
    value: V,
    span: crate::source::Span,
}

/// Solves every clause of `pred` and turns each solution's head into a request with `value`.
/// As in ProbLog, a body that depends on probabilistic facts only says which terms are asked
/// (`query(bid(I, T)) :- appears(I, T).` asks every `bid(I, T)` that can appear).
fn collect<V>(
    engine: &mut Engine,
    pred: PredKey,
    value: &mut dyn FnMut(&mut Engine, TermRef, crate::source::Span) -> Result<V, Halt>,
) -> Result<Vec<Request<V>>, Halt> {
    let mut out = Vec::new();
    let prog = engine.prog;
    for &cid in prog.clauses_of(pred) {
        let clause = &prog.clauses[cid as usize];
        // An error about the requested term points at it (`query(member(X, L))`).
        engine.goal_span = clause.head_argument_span(0).unwrap_or(clause.span);
        let m = engine.heap.mark();
        let base = engine.heap.instantiate(&clause.template, clause.nvars);
        let head = base + clause.head;
        let body = clause.body.map(|b| base + b);
        let true_goal = engine.heap.push(Cell::Atom(sym::TRUE));
        let mut found: Vec<(KeyId, V)> = Vec::new();
        let span = engine.goal_span;
        // An error about the value (`evidence(a, maybe)`) points at it.
        let value_span = clause.head_argument_span(1).unwrap_or(clause.span);
        engine.all_solutions(body.unwrap_or(true_goal), &mut |e, _| {
            let term = if pred.arity == 0 {
                e.keys.encode(&e.heap, head)
            } else {
                e.keys.encode(&e.heap, head + 1)
            };
            let v = value(e, head, value_span)?;
            found.push((term, v));
            Ok(())
        })?;
        engine.heap.undo(m);
        out.extend(
            found
                .into_iter()
                .map(|(term, value)| Request { term, value, span }),
        );
    }
    Ok(out)
}

/// The truth value of `evidence(A, V)` (true for `evidence(A)`).
fn evidence_value(
    e: &mut Engine,
    head: TermRef,
    span: crate::source::Span,
    arity: u32,
) -> Result<bool, Halt> {
    if arity == 1 {
        return Ok(true);
    }
    let v = e.heap.deref(head + 2);
    match e.heap.cell(v) {
        Cell::Atom(sym::TRUE) => Ok(true),
        Cell::Atom(sym::FALSE) | Cell::Atom(sym::FAIL) => Ok(false),
        _ => {
            let shown = e.show(v);
            Err(Halt::Error(Box::new(
                Diagnostic::new(
                    ErrorClass::InvalidValue,
                    "tablog::ground::evidence_value",
                    format!("evidence value `{shown}` is not `true` or `false`"),
                )
                .at(span, "here"),
            )))
        }
    }
}

/// The reward of `utility(L, R)`: a number or an arithmetic expression.
fn reward(e: &mut Engine, head: TermRef, span: crate::source::Span) -> Result<f64, Halt> {
    let r = head + 2;
    match arith::eval(e, r) {
        Ok(v) => Ok(v.as_f64()),
        Err(_) => {
            let shown = e.show(r);
            Err(Halt::Error(Box::new(
                Diagnostic::new(
                    ErrorClass::InvalidValue,
                    "tablog::ground::utility_value",
                    format!("the utility `{shown}` is not a number"),
                )
                .at(span, "in this utility")
                .help(
                    "write `utility(Literal, Number)`, or compute the number in the body with is/2",
                ),
            )))
        }
    }
}

fn ground_all(engine: &mut Engine, task: GroundTask) -> Result<(), Halt> {
    let pred = |name, arity| PredKey { name, arity };
    let mut evidence = collect(engine, pred(sym::EVIDENCE, 1), &mut |e, h, s| {
        evidence_value(e, h, s, 1)
    })?;
    evidence.extend(collect(engine, pred(sym::EVIDENCE, 2), &mut |e, h, s| {
        evidence_value(e, h, s, 2)
    })?);
    if task == GroundTask::Decisions {
        // As `problog dt` does: the utilities first, then the evidence, so the decisions are
        // met (and ordered, see `dt::decisions`) as ProbLog's ground program orders them.
        ground_decision_targets(engine)?;
        return ground_evidence(engine, evidence);
    }
    ground_evidence(engine, evidence)?;
    let mut propagated =
        (!engine.gp.evidence.is_empty()).then(|| evidence_propagation::Propagated::new(&engine.gp));
    if let Some(p) = &mut propagated {
        // As ProbLog's grounder: from here on a derivation that needs a literal the evidence
        // made false is not followed (so `q :- a, \+q.` with `evidence(a, false)` has no
        // negative cycle to report: q is simply false).
        engine.evidence_fixed = Some(p.fixed(&engine.gp).clone());
    }
    for req in collect(engine, pred(sym::QUERY, 1), &mut |_, _, _| Ok(()))? {
        let (targets, _) =
            ground_request(engine, req.term, req.span, true, false, propagated.as_mut())?;
        if let Some(g) = &mut engine.call_graph {
            let t = engine.last_table;
            g.query_tables.extend(targets.iter().map(|_| t));
        }
        engine.gp.queries.extend(targets);
    }
    Ok(())
}

fn ground_evidence(engine: &mut Engine, evidence: Vec<Request<bool>>) -> Result<(), Halt> {
    for req in evidence {
        let (targets, value) = ground_request(engine, req.term, req.span, req.value, true, None)?;
        for t in targets {
            engine.gp.evidence.push((t, value));
        }
    }
    Ok(())
}

/// The utilities and the `ensure_true` / `ensure_false` constraints of a decision problem.
fn ground_decision_targets(engine: &mut Engine) -> Result<(), Halt> {
    let pred = |name, arity| PredKey { name, arity };
    let utility = engine.prog.interner.lookup("utility");
    let utilities = match utility {
        Some(u) => collect(engine, pred(u, 2), &mut reward)?,
        None => Vec::new(),
    };
    // As in `problog dt`, which reads the distinct solutions of `utility(L, R)` into a
    // dictionary: one utility per literal, in the place of its first one, with the reward of
    // its last distinct solution (`utility(a, 1). utility(a, -1). utility(a, 1).` is -1).
    let mut unique: Vec<Request<f64>> = Vec::with_capacity(utilities.len());
    let mut slot: rustc_hash::FxHashMap<KeyId, usize> = Default::default();
    let mut seen: rustc_hash::FxHashSet<(KeyId, u64)> = Default::default();
    for req in utilities {
        if !seen.insert((req.term, req.value.to_bits())) {
            continue;
        }
        match slot.get(&req.term) {
            Some(&i) => unique[i].value = req.value,
            None => {
                slot.insert(req.term, unique.len());
                unique.push(req);
            }
        }
    }
    for req in unique {
        let (targets, positive) = ground_request(engine, req.term, req.span, true, true, None)?;
        for target in targets {
            engine.gp.utilities.push(Utility {
                target,
                positive,
                reward: req.value,
            });
        }
    }
    for (name, required) in [("ensure_true", true), ("ensure_false", false)] {
        let Some(s) = engine.prog.interner.lookup(name) else {
            continue;
        };
        if !engine.prog.is_defined(pred(s, 0)) {
            continue;
        }
        let m = engine.heap.mark();
        let atom = engine.heap.push(Cell::Atom(s));
        let term = engine.keys.encode(&engine.heap, atom);
        engine.heap.undo(m);
        let span = engine.prog.clauses[engine.prog.clauses_of(pred(s, 0))[0] as usize].span;
        let (targets, _) = ground_request(engine, term, span, true, true, None)?;
        engine
            .gp
            .constraints
            .extend(targets.into_iter().map(|t| (t, required)));
    }
    Ok(())
}

/// Grounds one requested term; `\\+ A` requests `A` with the opposite value (for a query,
/// the negated literal). Returns one target per answer, or one without a literal when there
/// is none. `is_evidence` also covers utilities and constraints (ground, never named `\\+`).
/// With `propagated` (queries, given evidence), the answers of a non-ground query that the
/// evidence rules out are left out, as ProbLog leaves them out.
fn ground_request(
    engine: &mut Engine,
    term: KeyId,
    span: crate::source::Span,
    value: bool,
    is_evidence: bool,
    mut propagated: Option<&mut evidence_propagation::Propagated>,
) -> Result<(Vec<Target>, bool), Halt> {
    engine.goal_span = span;
    engine.clause_stack.clear();
    engine.clause_bases.clear();
    let m = engine.heap.mark();
    let mut goal = engine.keys.decode(term, &mut engine.heap);
    let mut value = value;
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
            Diagnostic::new(
                ErrorClass::GroundingError,
                "tablog::ground::var_query",
                "invalid query: a query or evidence term is an unbound variable",
            )
            .at(span, "here"),
        )));
    }
    let request_key = engine.keys.encode(&engine.heap, goal);
    let query_vars = engine.keys.var_count(request_key);
    let answers = engine.answers_of(goal)?;
    engine.heap.undo(m);
    let mut targets = Vec::new();
    let mut named = ProblogNamed::NotAsked;
    for (key, node) in answers {
        // With the evidence's derivations cut (`Engine::evidence_fixed`), an answer's node can
        // differ from the evidence's node of the same atom: that one is asked too.
        let ground_call = engine.gp.ground_calls.get(&key).copied();
        if query_vars > 0
            && propagated.as_mut().is_some_and(|p| {
                p.is_false(&engine.gp, node)
                    || ground_call.is_some_and(|n| p.is_false(&engine.gp, n))
            })
        {
            continue;
        }
        let ground = engine.keys.is_ground(key);
        if !ground && (is_evidence || !engine.gp.nodes[node.0 as usize].certain) {
            let shown = engine.keys.show(key, &engine.interner);
            return Err(Halt::Error(Box::new(
                Diagnostic::new(
                    ErrorClass::NonGroundQuery,
                    "tablog::ground::non_ground_query",
                    format!(
                        "the query or evidence `{shown}` has a non-ground probabilistic answer"
                    ),
                )
                .at(span, "here")
                .help("query ground atoms, or make sure every answer binds all variables"),
            )));
        }
        let terms = if ground {
            vec![answer_term(engine, key, query_vars, negated_query)]
        } else {
            named_answer_terms(
                engine,
                key,
                request_key,
                query_vars,
                negated_query,
                &mut named,
            )
        };
        let lit = if negated_query {
            Lit::neg(node)
        } else {
            Lit::pos(node)
        };
        targets.extend(terms.into_iter().map(|term| Target {
            term,
            lit: Some(lit),
            span,
        }));
    }
    if targets.is_empty() {
        let term = answer_term(engine, request_key, query_vars, negated_query);
        let lit = if negated_query {
            Some(Lit::pos(engine.certain_node()?))
        } else {
            None
        };
        targets.push(Target { term, lit, span });
    }
    Ok((targets, value))
}

/// The answers of one request with ProbLog's variable names, found once its first non-ground
/// answer needs them.
enum ProblogNamed {
    NotAsked,
    Found(Option<Vec<Term>>),
}

/// A non-ground answer named as ProbLog names it: its variables numbered as ProbLog's engine
/// allocates them ([`problog_names`]; one name per numbering its derivations give, as ProbLog
/// prints them), or, where that module does not follow the derivation, as [`answer_term`]
/// numbers them.
fn named_answer_terms(
    engine: &mut Engine,
    key: KeyId,
    request: KeyId,
    query_vars: u32,
    negated: bool,
    named: &mut ProblogNamed,
) -> Vec<Term> {
    if let ProblogNamed::NotAsked = named {
        let request = engine
            .keys
            .term(request, &engine.interner, &|n| format!("_G{n}"));
        *named = ProblogNamed::Found(problog_names::problog_answers(
            engine.prog,
            &engine.interner,
            &request,
            &mut engine.naming_steps,
        ));
    }
    let fallback = answer_term(engine, key, query_vars, false);
    let mut terms = match named {
        ProblogNamed::Found(Some(names)) => problog_names::variants_of(&fallback, names),
        _ => Vec::new(),
    };
    if terms.is_empty() {
        terms.push(fallback);
    }
    terms
        .into_iter()
        .map(|t| as_requested(t, negated))
        .collect()
}

/// An answer as tablog names it: variables left in it are named `X<n>`, numbered in order
/// of appearance after the query's own variables; `\+(A)` for a negated query.
fn answer_term(engine: &Engine, key: KeyId, query_vars: u32, negated: bool) -> Term {
    let term = engine.keys.term(key, &engine.interner, &|n| {
        format!("X{}", query_vars + n + 1)
    });
    as_requested(term, negated)
}

/// An answer's name for a negated query is `\+(A)`.
fn as_requested(term: Term, negated: bool) -> Term {
    if negated {
        Term::compound("\\+", vec![term])
    } else {
        term
    }
}
