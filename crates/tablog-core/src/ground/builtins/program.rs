//! Access to the program itself: `clause/2`, `clause/3` (with the clause's probability),
//! `try_call/1..8` (fails where `call` would raise `UnknownClause`), `error/1..9` (a
//! `UserError`), and `subquery/2,3,5` (nested inference: the probability of each answer of a
//! goal, optionally given evidence, as a number).

use super::{mode_error, unify_then, Builtin};
use crate::diagnostics::ErrorClass;
use crate::ground::engine::{Cont, Engine, Halt, Res};
use crate::ground::ground_program::{Lit, Target};
use crate::ground::heap::TermRef;
use crate::ir::symbol::sym;
use crate::ir::term::{Cell, PredKey};
use crate::term::Term;

pub const TABLE: &[(&str, u32, Builtin)] = &[
    ("clause", 2, |e, a, k| clause(e, a, k, false)),
    ("clause", 3, |e, a, k| clause(e, a, k, true)),
    ("try_call", 1, |e, a, k| try_call(e, a, 0, k)),
    ("try_call", 2, |e, a, k| try_call(e, a, 1, k)),
    ("try_call", 3, |e, a, k| try_call(e, a, 2, k)),
    ("try_call", 4, |e, a, k| try_call(e, a, 3, k)),
    ("try_call", 5, |e, a, k| try_call(e, a, 4, k)),
    ("call_nc", 1, |e, a, k| e.solve(a, k)),
    ("error", 1, |e, a, _| Err(user_error(e, a, 1))),
    ("error", 2, |e, a, _| Err(user_error(e, a, 2))),
    ("error", 3, |e, a, _| Err(user_error(e, a, 3))),
    ("error", 4, |e, a, _| Err(user_error(e, a, 4))),
    ("error", 5, |e, a, _| Err(user_error(e, a, 5))),
    ("error", 6, |e, a, _| Err(user_error(e, a, 6))),
    ("error", 7, |e, a, _| Err(user_error(e, a, 7))),
    ("error", 8, |e, a, _| Err(user_error(e, a, 8))),
    ("error", 9, |e, a, _| Err(user_error(e, a, 9))),
    ("assertz", 1, assertz),
    ("assert", 1, assertz),
    ("retract", 1, |e, a, k| retract(e, a, k, false)),
    ("retractall", 1, |e, a, k| retract(e, a, k, true)),
    ("subquery", 2, |e, a, k| subquery(e, a, None, k)),
    ("subquery", 3, |e, a, k| subquery(e, a, Some(a + 2), k)),
    ("subquery", 5, |e, a, k| {
        check_subquery_names(e, a + 3, a + 4)?;
        subquery(e, a, Some(a + 2), k)
    }),
];

/// ProbLog's semirings whose result is the probability, and its compilers.
const PROBABILITY_SEMIRINGS: &[&str] = &["prob", "logprob"];
const PROBLOG_EVALUATORS: &[&str] = &[
    "sdd", "sddx", "bdd", "nnf", "ddnnf", "kbest", "fsdd", "fbdd",
];

/// `subquery/5`'s semiring and evaluator names: any of ProbLog's, as strings or atoms. The
/// evaluator only picks ProbLog's compiler, so tablog uses its own for every name.
fn check_subquery_names(e: &Engine, semiring: TermRef, evaluator: TermRef) -> Result<(), Halt> {
    let text = |t: TermRef| match e.heap.cell(e.heap.deref(t)) {
        Cell::Atom(a) | Cell::Str(a) => Some(e.name(a).to_string()),
        _ => None,
    };
    let Some(s) = text(semiring) else {
        return Err(mode_error(e, "subquery/5: the semiring must be a string"));
    };
    if !PROBABILITY_SEMIRINGS.contains(&s.as_str()) {
        let (class, what) = if s == "symbolic" {
            (
                ErrorClass::UnsupportedFeature,
                "is not supported (tablog computes numbers)",
            )
        } else {
            (ErrorClass::GroundingError, "is not one of ProbLog's")
        };
        return Err(e.error(
            class,
            "tablog::builtin::subquery_semiring",
            format!("subquery/5: the semiring \"{s}\" {what}; use \"prob\" or \"logprob\""),
        ));
    }
    let Some(v) = text(evaluator) else {
        return Err(mode_error(e, "subquery/5: the evaluator must be a string"));
    };
    if !PROBLOG_EVALUATORS.contains(&v.as_str()) {
        return Err(e.error(
            ErrorClass::GroundingError,
            "tablog::builtin::subquery_evaluator",
            format!(
                "subquery/5: the evaluator \"{v}\" is not one of ProbLog's ({})",
                PROBLOG_EVALUATORS.join(", ")
            ),
        ));
    }
    Ok(())
}

/// Each clause whose head unifies with the first argument; the body as written (probabilistic
/// annotations stripped) and, for `clause/3`, the probability of the clause.
fn clause(e: &mut Engine, args: TermRef, k: Cont, with_prob: bool) -> Res {
    let prog = e.prog;
    let ids: Vec<u32> = match e.heap.functor_of(args) {
        Some((f, n, _)) => prog.clauses_of(PredKey { name: f, arity: n }).to_vec(),
        None if e.heap.is_var(args) => (0..prog.clauses.len() as u32)
            .filter(|&c| user_clause(e, c))
            .collect(),
        None => return Err(mode_error(e, "clause/2 needs a callable head")),
    };
    for cid in ids {
        if e.retracted.contains(&cid) {
            continue;
        }
        let c = &prog.clauses[cid as usize];
        let m = e.heap.mark();
        let base = e.heap.instantiate(&c.template, c.nvars);
        let (body, prob) = split_body(e, c.body.map(|b| base + b))?;
        let p = e.heap.push(prob);
        let ok = e.heap.unify(args, base + c.head)
            && e.heap.unify(args + 1, body)
            && (!with_prob || e.heap.unify(args + 2, p));
        let r = if ok { k(e) } else { Ok(()) };
        e.heap.undo(m);
        r?;
    }
    Ok(())
}

/// A clause of the program proper (not a library helper, not a query or evidence fact).
fn user_clause(e: &Engine, cid: u32) -> bool {
    let c = &e.prog.clauses[cid as usize];
    match c.template.cells.get(c.head as usize) {
        Some(Cell::Functor(f, _) | Cell::Atom(f)) => {
            let name = e.prog.interner.name(*f);
            !name.starts_with('$') && !matches!(name, "query" | "evidence")
        }
        _ => false,
    }
}

/// A lowered body → the body as written and the clause's probability.
fn split_body(e: &mut Engine, body: Option<TermRef>) -> Result<(TermRef, Cell), Halt> {
    let Some(b) = body.map(|b| e.heap.deref(b)) else {
        return Ok((e.heap.push(Cell::Atom(sym::TRUE)), Cell::Float(1.0)));
    };
    let choice = |e: &Engine, t: TermRef| {
        matches!(e.heap.cell(e.heap.deref(t)), Cell::Functor(sym::CHOICE, 5))
    };
    let (written, choice_goal) = if choice(e, b) {
        (e.heap.push(Cell::Atom(sym::TRUE)), Some(e.heap.deref(b)))
    } else if matches!(e.heap.cell(b), Cell::Functor(sym::COMMA, 2)) && choice(e, b + 2) {
        (b + 1, Some(e.heap.deref(b + 2)))
    } else {
        (b, None)
    };
    let prob = match choice_goal {
        None => Cell::Float(1.0),
        Some(g) => {
            let index = super::int_arg(e, g + 2).unwrap_or(0) as usize;
            let items = e.heap.list_items(g + 3).unwrap_or_default();
            match items.get(index) {
                Some(&t) if e.heap.is_ground(t) => crate::ground::engine::arith::eval(e, t)?.cell(),
                Some(&t) => e.heap.arg_cell(t),
                None => Cell::Float(1.0),
            }
        }
    };
    Ok((written, prob))
}

fn try_call(e: &mut Engine, args: TermRef, extra: u32, k: Cont) -> Res {
    let goal = e.add_args(args, extra, args + 1)?;
    let Some((f, n, _)) = e.heap.functor_of(goal) else {
        return Ok(());
    };
    let pred = PredKey { name: f, arity: n };
    if !e.prog.is_defined(pred) && !e.builtins.is_builtin(e.name(f), n as usize) {
        return Ok(());
    }
    // An unknown predicate anywhere inside the goal makes it fail; one after it is an error.
    let mut in_continuation = false;
    let r = e.solve(goal, &mut |e: &mut Engine| {
        let r = k(e);
        in_continuation |= r.is_err();
        r
    });
    match r {
        Err(Halt::Error(d)) if !in_continuation && d.class == ErrorClass::UnknownClause => Ok(()),
        other => other,
    }
}

/// `assertz(Clause)`: adds a fact or `(H :- B)` for calls made from now on (as in ProbLog,
/// where it resets the tables; here tables already complete keep their answers).
fn assertz(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let d = e.heap.deref(args);
    let head = match e.heap.cell(d) {
        Cell::Functor(sym::NECK, 2) => d + 1,
        _ => d,
    };
    let Some((f, n, _)) = e.heap.functor_of(head) else {
        return Err(mode_error(e, "assertz/1 needs a callable clause"));
    };
    e.assert_clause(PredKey { name: f, arity: n }, d);
    k(e)
}

/// `retract(H)` removes the first clause whose head unifies with `H` (failing if there is
/// none), `retractall(H)` every such clause; as in ProbLog, neither binds `H`'s variables.
fn retract(e: &mut Engine, args: TermRef, k: Cont, all: bool) -> Res {
    let Some((f, n, _)) = e.heap.functor_of(args) else {
        return Err(mode_error(e, "retract/1 needs a callable head"));
    };
    let removed = e.retract_clauses(PredKey { name: f, arity: n }, args, all);
    if removed || all {
        k(e)
    } else {
        Ok(())
    }
}

/// `error(A, B, ...)`: stops with a `UserError` whose message is the arguments' text.
fn user_error(e: &Engine, args: TermRef, n: u32) -> Halt {
    let text: String = (0..n)
        .map(|i| {
            let d = e.heap.deref(args + i);
            match e.heap.cell(d) {
                Cell::Atom(a) | Cell::Str(a) => e.name(a).to_string(),
                _ => e.show(d),
            }
        })
        .collect();
    e.error(ErrorClass::UserError, "tablog::builtin::error", text)
}

/// `subquery(Goal, P)`, `subquery(Goal, P, Evidence)`: grounds `Goal` (and the evidence
/// list, whose items may be `\+ A`) in a fresh engine over the same program, evaluates it
/// with the session's evaluator, and gives each answer with its probability.
fn subquery(e: &mut Engine, args: TermRef, evidence: Option<TermRef>, k: Cont) -> Res {
    let Some(evaluate) = e.evaluator else {
        return Err(e.error(
            ErrorClass::UnsupportedFeature,
            "tablog::builtin::subquery",
            "subquery/2 needs an evaluator".into(),
        ));
    };
    let mut sub = Engine::new(e.prog, e.builtins.clone());
    sub.interner = e.interner.clone();
    sub.budget = e.budget.clone();
    sub.evaluator = e.evaluator;
    sub.goal_span = e.here();
    let goal = copy_into(e, args, &mut sub);
    let answers = sub.answers_of(goal)?;
    let items = match evidence {
        Some(ev) => e
            .heap
            .list_items(ev)
            .ok_or_else(|| mode_error(e, "subquery/3 needs a list of evidence"))?,
        None => Vec::new(),
    };
    for it in items {
        let mut t = copy_into(e, it, &mut sub);
        let mut value = true;
        if let Cell::Functor(sym::NOT_PROVABLE | sym::NOT, 1) = sub.heap.cell(sub.heap.deref(t)) {
            t = sub.heap.deref(t) + 1;
            value = false;
        }
        let found = sub.answers_of(t)?;
        let span = sub.goal_span;
        let target = match found.first() {
            Some(&(_, node)) => Target {
                term: Term::atom(""),
                lit: Some(Lit::pos(node)),
                span,
            },
            None => Target {
                term: Term::atom(""),
                lit: None,
                span,
            },
        };
        sub.gp.evidence.push((target, value));
    }
    let span = sub.goal_span;
    sub.gp.queries = answers
        .iter()
        .map(|&(_, node)| Target {
            term: Term::atom(""),
            lit: Some(Lit::pos(node)),
            span,
        })
        .collect();
    let mut gp = std::mem::take(&mut sub.gp);
    gp.keys = std::mem::take(&mut sub.keys);
    gp.interner = std::mem::take(&mut sub.interner);
    let probs = evaluate(&gp).map_err(|mut d| Halt::Error(Box::new(d.remove(0))))?;
    e.interner = std::mem::take(&mut gp.interner);
    if answers.is_empty() {
        // No answer at all: probability 0, as ProbLog reports it (the goal left as given).
        let pt = e.heap.push(Cell::Float(0.0));
        return unify_then(e, args + 1, pt, k);
    }
    for (&(key, _), p) in answers.iter().zip(probs) {
        let m = e.heap.mark();
        let answer = gp.keys.decode(key, &mut e.heap);
        let pt = e
            .heap
            .push(Cell::Float(crate::ir::pretty::problog_round(p)));
        let r = if e.heap.unify(args, answer) {
            unify_then(e, args + 1, pt, k)
        } else {
            Ok(())
        };
        e.heap.undo(m);
        r?;
    }
    Ok(())
}

/// Copies a term from `e`'s heap onto `sub`'s heap (through `e`'s key encoding).
fn copy_into(e: &mut Engine, t: TermRef, sub: &mut Engine) -> TermRef {
    let key = e.keys.encode(&e.heap, t);
    e.keys.decode(key, &mut sub.heap)
}
