//! ProbLog's names for the free variables of non-ground answers: the program and one request
//! → the answers of the request with their variables numbered as ProbLog 2.3's engine numbers
//! them (`q(X2,X2)` for `q(X, X).`; `V_<k>` for the clause variables `clause/2` returns).
//!
//! ProbLog names a variable by the negative number its engine gives it in a call's context,
//! and those numbers follow the engine's allocation at every clause entry and call return
//! (`engine_stack.py`, `engine_unify.py`). tablog's own engine shares nothing of that layout,
//! so this module replays it: a small depth-first interpreter over the program's clauses whose
//! contexts, head unification and call returns follow ProbLog's rules step by step. It decides
//! nothing about truth or probability (the grounder does); it only finds, for an answer the
//! grounder derived, the numbering ProbLog prints. Anything it does not replay exactly
//! (recursion through a variant call, builtins beyond unification, type tests and `clause/2`,
//! asserted clauses, a budget of steps) gives up, and the caller keeps tablog's numbering.

use crate::ir::program::Program;
use crate::ir::symbol::{sym, Interner, Sym};
use crate::ir::term::{Cell, PredKey, Template};
use crate::term::Term;
use rustc_hash::FxHashMap;
use unify::{
    context_min_var, substitute_call_args, unify_call_return, unify_value, unless_failed, Stop,
    Subst, MAX_DEPTH, R, V,
};

mod unify;

/// Steps (goals run) one request may take before the interpreter gives up.
const STEP_BUDGET: u32 = 20_000;
/// Steps all the requests of one grounding may take together (many non-ground queries over a
/// program the interpreter cannot finish on do not add up to more than a fraction of a second).
pub const TOTAL_STEP_BUDGET: u32 = 200_000;
/// Nested calls past which it gives up (it recurses on them).
const MAX_CALL_DEPTH: usize = 100;

/// A result: its context (or argument tuple) and whether it holds in every world.
#[derive(Clone)]
struct Found {
    values: Vec<V>,
    certain: bool,
}

struct Interp<'a> {
    prog: &'a Program,
    interner: &'a Interner,
    steps: u32,
    max_steps: u32,
    /// Variant calls being run (the interpreter does not replay ProbLog's cycle handling).
    active: Vec<(PredKey, Vec<V>)>,
    /// The results of completed calls: a call's arguments are numbered from -1 whoever makes
    /// it, so its results are the same each time (ProbLog's cache, which keeps them so too).
    completed: FxHashMap<(PredKey, Vec<V>), Vec<Found>>,
    /// Each clause as ProbLog compiles it, decoded once however often it is called.
    compiled: FxHashMap<u32, std::rc::Rc<Compiled>>,
}

/// The answers ProbLog's engine gives for `request`, as terms whose variables carry ProbLog's
/// names, or `None` where this module does not replay the derivation. `budget`: the steps
/// left to the grounding's requests, less the ones this one takes.
pub fn problog_answers(
    prog: &Program,
    interner: &Interner,
    request: &Term,
    budget: &mut u32,
) -> Option<Vec<Term>> {
    let mut interp = Interp {
        prog,
        interner,
        steps: 0,
        max_steps: STEP_BUDGET.min(*budget),
        active: Vec::new(),
        completed: FxHashMap::default(),
        compiled: FxHashMap::default(),
    };
    let mut names = FxHashMap::default();
    let goal = of_term(request, interner, &mut |name| {
        let next = -(names.len() as i64) - 1;
        *names.entry(name.to_string()).or_insert(next)
    })
    .ok()?;
    let (name, args) = match goal {
        V::Atom(f) => (f, Vec::new()),
        V::App(f, args) => (f, args),
        _ => return None,
    };
    let found = interp.call_top(name, args);
    *budget -= interp.steps.min(*budget);
    let found = found.ok()?;
    Some(
        found
            .into_iter()
            .map(|f| to_term(&V::App(name, f.values), interner))
            .map(|t| strip_atom_call(t, name, interner))
            .collect(),
    )
}

/// `to_term` builds a compound; a request of arity 0 prints as its atom.
fn strip_atom_call(t: Term, name: Sym, interner: &Interner) -> Term {
    match t {
        Term::Compound(_, args) if args.is_empty() => Term::Atom(interner.name(name).into()),
        t => t,
    }
}

/// An answer term as the interpreter reads it; `var` numbers a variable by its name.
fn of_term(t: &Term, interner: &Interner, var: &mut impl FnMut(&str) -> i64) -> R<V> {
    let sym = |name: &str| interner.lookup_written(name).ok_or(Stop::GiveUp);
    Ok(match t {
        Term::Var(name) => V::Var(var(name)),
        Term::Atom(a) => V::Atom(sym(a)?),
        Term::Int(i) => V::Int(*i),
        Term::Float(f) => V::Float(f.to_bits()),
        Term::Str(s) => V::Str(sym(s)?),
        Term::Compound(f, args) => V::App(
            sym(f)?,
            args.iter()
                .map(|a| of_term(a, interner, var))
                .collect::<R<Vec<_>>>()?,
        ),
    })
}

/// A value as a term: `Var(-n)` is `X<n>`, `Named(k)` is `V_k` (the names ProbLog prints).
fn to_term(v: &V, interner: &Interner) -> Term {
    match v {
        V::Anon => Term::Var("_".into()),
        V::Var(n) if *n < 0 => Term::Var(format!("X{}", -n)),
        V::Var(n) => Term::Var(format!("A{}", n + 1)),
        V::Named(k) => Term::Var(format!("V_{k}")),
        V::Atom(s) => Term::Atom(interner.written_name(*s).into()),
        V::Int(i) => Term::Int(*i),
        V::Float(f) => Term::Float(f64::from_bits(*f)),
        V::Str(s) => Term::Str(interner.name(*s).into()),
        V::App(f, args) => Term::Compound(
            interner.name(*f).into(),
            args.iter().map(|a| to_term(a, interner)).collect(),
        ),
    }
}

/// The terms in `named` that are variants of `answer` (tablog's numbering), each once:
/// ProbLog prints one name per numbering, so an answer that two derivations number apart is
/// printed twice (`p2(X4,X5)` and `p2(X2,X3)`); empty when none is a variant.
pub fn variants_of(answer: &Term, named: &[Term]) -> Vec<Term> {
    let mut out: Vec<Term> = Vec::new();
    for candidate in named {
        let mut forward = FxHashMap::default();
        let mut backward = FxHashMap::default();
        if variant(answer, candidate, &mut forward, &mut backward)
            && !out.iter().any(|t| same_names(t, candidate))
        {
            out.push(candidate.clone());
        }
    }
    out
}

/// Equality that also compares variable names.
fn same_names(a: &Term, b: &Term) -> bool {
    match (a, b) {
        (Term::Var(x), Term::Var(y)) => x == y,
        (Term::Compound(f, xs), Term::Compound(g, ys)) => {
            f == g && xs.len() == ys.len() && xs.iter().zip(ys).all(|(x, y)| same_names(x, y))
        }
        (Term::Var(_), _) | (_, Term::Var(_)) => false,
        (x, y) => x == y,
    }
}

/// Whether `a` and `b` are equal up to a one-to-one renaming of their variables.
fn variant<'t>(
    a: &'t Term,
    b: &'t Term,
    forward: &mut FxHashMap<&'t str, &'t str>,
    backward: &mut FxHashMap<&'t str, &'t str>,
) -> bool {
    match (a, b) {
        (Term::Var(x), Term::Var(y)) => {
            *forward.entry(x).or_insert(y) == y.as_str()
                && *backward.entry(y).or_insert(x) == x.as_str()
        }
        (Term::Compound(f, xs), Term::Compound(g, ys)) => {
            f == g
                && xs.len() == ys.len()
                && xs
                    .iter()
                    .zip(ys)
                    .all(|(x, y)| variant(x, y, forward, backward))
        }
        (Term::Var(_), _) | (_, Term::Var(_)) => false,
        (x, y) => x == y,
    }
}

// ---- ProbLog's evaluation (engine_stack.py), for the names only ----

/// A clause as ProbLog compiles it: head arguments and body with its variables numbered as
/// slots in order of first appearance (head first), `_` each a slot of its own.
struct Compiled {
    head: Vec<V>,
    body: Option<V>,
    slots: usize,
    /// A probabilistic clause (its answers are never certain).
    uncertain: bool,
}

fn compile(template: &Template, head: u32, body: Option<u32>) -> R<Compiled> {
    let mut slots: FxHashMap<u32, i64> = FxHashMap::default();
    let head = decode(template, head, &mut slots, 0)?;
    let head = match head {
        V::App(_, args) => args,
        _ => Vec::new(),
    };
    let mut uncertain = false;
    let body = match body {
        Some(b) => {
            let goal = decode(template, b, &mut slots, 0)?;
            strip_choices(goal, &mut uncertain)
        }
        None => None,
    };
    Ok(Compiled {
        head,
        body,
        slots: slots.len(),
        uncertain,
    })
}

/// The body without lowering's `'$choice'/5` goals (ProbLog keeps the choice in the clause's
/// own node); `None` when nothing is left.
fn strip_choices(goal: V, uncertain: &mut bool) -> Option<V> {
    match goal {
        V::App(f, args) if f == sym::CHOICE && args.len() == 5 => {
            *uncertain = true;
            None
        }
        V::App(f, mut args) if f == sym::COMMA && args.len() == 2 => {
            let b = args.pop().and_then(|b| strip_choices(b, uncertain));
            let a = args.pop().and_then(|a| strip_choices(a, uncertain));
            match (a, b) {
                (Some(a), Some(b)) => Some(V::App(f, vec![a, b])),
                (a, b) => a.or(b),
            }
        }
        g => Some(g),
    }
}

fn decode(t: &Template, at: u32, slots: &mut FxHashMap<u32, i64>, depth: usize) -> R<V> {
    if depth > MAX_DEPTH {
        return Err(Stop::GiveUp);
    }
    let cell = *t.cells.get(at as usize).ok_or(Stop::GiveUp)?;
    Ok(match cell {
        Cell::Var(n) => {
            let next = slots.len() as i64;
            V::Var(*slots.entry(n).or_insert(next))
        }
        Cell::Ref(i) => decode(t, i, slots, depth + 1)?,
        Cell::Atom(s) => V::Atom(s),
        Cell::Int(i) => V::Int(i),
        Cell::Float(f) => V::Float(f.to_bits()),
        Cell::Str(s) => V::Str(s),
        Cell::Functor(f, n) => V::App(
            f,
            (1..=n)
                .map(|k| decode(t, at + k, slots, depth + 1))
                .collect::<R<Vec<_>>>()?,
        ),
    })
}

impl Interp<'_> {
    fn step(&mut self) -> R<()> {
        self.steps += 1;
        if self.steps > self.max_steps {
            Err(Stop::GiveUp)
        } else {
            Ok(())
        }
    }

    fn name(&self, s: Sym) -> &str {
        self.interner.name(s)
    }

    fn is_user(&self, key: PredKey) -> bool {
        self.prog.preds.contains_key(&key)
    }

    /// The request itself: a user predicate's results, or a builtin's, with no call return
    /// around them (ProbLog's `_ground`).
    fn call_top(&mut self, name: Sym, args: Vec<V>) -> R<Vec<Found>> {
        let key = PredKey {
            name,
            arity: args.len() as u32,
        };
        if self.is_user(key) {
            self.define(key, args)
        } else {
            self.builtin(name, args)
        }
    }

    /// Clause `id` compiled, from the cache.
    fn compiled(&mut self, id: u32) -> R<std::rc::Rc<Compiled>> {
        if let Some(c) = self.compiled.get(&id) {
            return Ok(c.clone());
        }
        let clause = &self.prog.clauses[id as usize];
        let c = std::rc::Rc::new(compile(&clause.template, clause.head, clause.body)?);
        self.compiled.insert(id, c.clone());
        Ok(c)
    }

    /// A define node: the results of each clause of `key` for the call context `args`, each
    /// distinct result once (in the order first found; certain if any derivation of it is).
    fn define(&mut self, key: PredKey, args: Vec<V>) -> R<Vec<Found>> {
        let call = (key, args);
        if let Some(done) = self.completed.get(&call) {
            return Ok(done.clone());
        }
        if self.prog.dynamic.contains(&key)
            || self.active.len() >= MAX_CALL_DEPTH
            || self.active.contains(&call)
        {
            return Err(Stop::GiveUp);
        }
        self.active.push(call.clone());
        let mut out: Vec<Found> = Vec::new();
        for &id in self.prog.clauses_of(key) {
            let compiled = self.compiled(id)?;
            for found in self.clause(&compiled, &call.1)? {
                match out.iter_mut().find(|f| f.values == found.values) {
                    Some(seen) => seen.certain |= found.certain,
                    None => out.push(found),
                }
            }
        }
        self.active.pop();
        self.completed.insert(call, out.clone());
        Ok(out)
    }

    /// `eval_fact` for a ground clause without a body, `eval_clause` for the others.
    fn clause(&mut self, c: &Compiled, call: &[V]) -> R<Vec<Found>> {
        self.step()?;
        if c.body.is_none() && c.slots == 0 {
            let mut source = Subst::default();
            let mut context = call.to_vec();
            for (a, h) in call.iter().zip(&c.head) {
                if unless_failed(unify_head(a, h, &mut context, &mut source))?.is_none() {
                    return Ok(Vec::new());
                }
            }
            return Ok(vec![Found {
                values: c.head.clone(),
                certain: !c.uncertain,
            }]);
        }
        let mut context = vec![V::Anon; c.slots];
        let mut source = Subst::default();
        for (a, h) in call.iter().zip(&c.head) {
            if unless_failed(unify_head(a, h, &mut context, &mut source))?.is_none() {
                return Ok(Vec::new());
            }
        }
        let mut cc = context_min_var(&context)?;
        for v in context.iter_mut() {
            if *v == V::Anon {
                cc -= 1;
                *v = V::Var(cc);
            }
        }
        let body = c.body.clone().unwrap_or(V::Atom(sym::TRUE));
        let results = self.goal(&body, context)?;
        results
            .into_iter()
            .map(|f| {
                let values = c
                    .head
                    .iter()
                    .map(|h| h.apply(&mut |x| slot_value(x, &f.values)))
                    .collect::<R<Vec<_>>>()?;
                Ok(Found {
                    values,
                    certain: f.certain && !c.uncertain,
                })
            })
            .collect()
    }

    /// A body goal run in `context`: its result contexts.
    fn goal(&mut self, g: &V, context: Vec<V>) -> R<Vec<Found>> {
        self.step()?;
        let (f, args) = match g {
            V::Atom(f) => (*f, &[][..]),
            V::App(f, args) => (*f, &args[..]),
            _ => return Err(Stop::GiveUp),
        };
        match (self.name(f), args.len()) {
            (",", 2) => {
                let mut out = Vec::new();
                for first in self.goal(&args[0], context)? {
                    for second in self.goal(&args[1], first.values)? {
                        out.push(Found {
                            values: second.values,
                            certain: first.certain && second.certain,
                        });
                    }
                }
                Ok(out)
            }
            (";", 2) => {
                if let V::App(c, _) = &args[0] {
                    if matches!(self.name(*c), "->" | "*->") {
                        return Err(Stop::GiveUp);
                    }
                }
                let mut out = self.goal(&args[0], context.clone())?;
                out.extend(self.goal(&args[1], context)?);
                Ok(out)
            }
            ("\\+" | "not", 1) => {
                let inner = self.goal(&args[0], context.clone())?;
                if inner.iter().any(|f| f.certain) {
                    Ok(Vec::new())
                } else {
                    Ok(vec![Found {
                        values: context,
                        certain: inner.is_empty(),
                    }])
                }
            }
            ("->" | "*->" | "call" | "findall" | "forall" | "once" | "ignore", _) => {
                Err(Stop::GiveUp)
            }
            _ => self.call(f, args, context),
        }
    }

    /// `eval_call`: the arguments renumbered for the callee, its results brought back.
    fn call(&mut self, f: Sym, args: &[V], context: Vec<V>) -> R<Vec<Found>> {
        let min_var = context_min_var(&context)?;
        let (call_args, translate) = substitute_call_args(args, &context)?;
        let key = PredKey {
            name: f,
            arity: args.len() as u32,
        };
        let results = if self.is_user(key) {
            self.define(key, call_args.clone())?
        } else {
            self.builtin(f, call_args.clone())?
        };
        let mut out = Vec::new();
        for r in results {
            if r.values.len() != call_args.len() {
                return Err(Stop::GiveUp);
            }
            let back = unify_call_return(&r.values, &call_args, &context, &translate, min_var);
            if let Some(values) = unless_failed(back)? {
                out.push(Found {
                    values,
                    certain: r.certain,
                });
            }
        }
        Ok(out)
    }

    /// The builtins whose results this module replays: unification, the type tests and
    /// comparisons of terms, `clause/2`.
    fn builtin(&mut self, f: Sym, args: Vec<V>) -> R<Vec<Found>> {
        let unify = |x: &V, y: &V| unless_failed(unify_value(x, y, &mut Subst::default()));
        let ok = match (self.name(f), &args[..]) {
            ("true", []) => true,
            ("fail" | "false", []) => false,
            ("=", [x, y]) => {
                return Ok(unify(x, y)?
                    .map(|r| Found {
                        values: vec![r.clone(), r],
                        certain: true,
                    })
                    .into_iter()
                    .collect());
            }
            ("\\=", [x, y]) => unify(x, y)?.is_none(),
            ("==", [x, y]) => x == y,
            ("\\==", [x, y]) => x != y,
            ("var", [x]) => x.is_var(),
            ("nonvar", [x]) => !x.is_var(),
            ("ground", [x]) => x.is_ground(),
            ("atom", [x]) => matches!(x, V::Atom(_)),
            ("atomic", [x]) => matches!(x, V::Atom(_) | V::Int(_) | V::Float(_) | V::Str(_)),
            ("compound", [x]) => matches!(x, V::App(..)),
            ("callable", [x]) => matches!(x, V::App(..) | V::Atom(_)),
            ("number", [x]) => matches!(x, V::Int(_) | V::Float(_)),
            ("integer", [x]) => matches!(x, V::Int(_)),
            ("float", [x]) => matches!(x, V::Float(_)),
            ("is", [x, e]) => {
                let value = self.evaluate(e)?.value();
                return Ok(unify(x, &value)?
                    .map(|_| Found {
                        values: vec![value, e.clone()],
                        certain: true,
                    })
                    .into_iter()
                    .collect());
            }
            (op @ ("<" | ">" | "=<" | ">=" | "=:=" | "=\\="), [x, y]) => {
                let (x, y) = (self.evaluate(x)?, self.evaluate(y)?);
                let order = x.compare(&y).ok_or(Stop::GiveUp)?;
                match op {
                    "<" => order.is_lt(),
                    ">" => order.is_gt(),
                    "=<" => order.is_le(),
                    ">=" => order.is_ge(),
                    "=:=" => order.is_eq(),
                    _ => order.is_ne(),
                }
            }
            ("clause", [_, _]) => return self.clause_builtin(args),
            _ => return Err(Stop::GiveUp),
        };
        Ok(if ok {
            vec![Found {
                values: args,
                certain: true,
            }]
        } else {
            Vec::new()
        })
    }

    /// The value of a ground arithmetic expression, for the operations whose result ProbLog
    /// computes as tablog does (integer `+ - * // mod` with Python's floor rounding, `/` as a
    /// float, `min`, `max`, `abs`, unary `-`); anything else gives up.
    fn evaluate(&self, e: &V) -> R<Num> {
        let (f, args) = match e {
            V::Int(i) => return Ok(Num::Int(*i)),
            V::Float(x) => return Ok(Num::Float(f64::from_bits(*x))),
            V::App(f, args) => (*f, args),
            _ => return Err(Stop::GiveUp),
        };
        let args = args
            .iter()
            .map(|a| self.evaluate(a))
            .collect::<R<Vec<_>>>()?;
        let int = |r: Option<i64>| r.map(Num::Int).ok_or(Stop::GiveUp);
        Ok(match (self.name(f), &args[..]) {
            ("-", [Num::Int(a)]) => int(a.checked_neg())?,
            ("-", [a]) => Num::Float(-a.float()),
            ("abs", [Num::Int(a)]) => int(a.checked_abs())?,
            ("abs", [a]) => Num::Float(a.float().abs()),
            ("+", [Num::Int(a), Num::Int(b)]) => int(a.checked_add(*b))?,
            ("-", [Num::Int(a), Num::Int(b)]) => int(a.checked_sub(*b))?,
            ("*", [Num::Int(a), Num::Int(b)]) => int(a.checked_mul(*b))?,
            ("//", [Num::Int(a), Num::Int(b)]) if *b != 0 => int(floor_div(*a, *b))?,
            ("mod", [Num::Int(a), Num::Int(b)]) if *b != 0 => int(floor_mod(*a, *b))?,
            ("+", [a, b]) => Num::Float(a.float() + b.float()),
            ("-", [a, b]) => Num::Float(a.float() - b.float()),
            ("*", [a, b]) => Num::Float(a.float() * b.float()),
            ("/", [a, b]) if b.float() != 0.0 => Num::Float(a.float() / b.float()),
            (op @ ("min" | "max"), [a, b]) => {
                let order = a.compare(b).ok_or(Stop::GiveUp)?;
                let first = if op == "min" {
                    order.is_le()
                } else {
                    order.is_ge()
                };
                if first {
                    *a
                } else {
                    *b
                }
            }
            _ => return Err(Stop::GiveUp),
        })
    }

    /// `clause(H, B)` with a callable `H`: each clause of its predicate whose head and body
    /// unify, returned with the clause's variables as `V_<slot>`.
    fn clause_builtin(&mut self, args: Vec<V>) -> R<Vec<Found>> {
        let key = match &args[0] {
            V::Atom(f) => PredKey { name: *f, arity: 0 },
            V::App(f, a) => PredKey {
                name: *f,
                arity: a.len() as u32,
            },
            _ => return Err(Stop::GiveUp),
        };
        if self.prog.dynamic.contains(&key) {
            return Err(Stop::GiveUp);
        }
        let mut out = Vec::new();
        for &id in self.prog.clauses_of(key) {
            let c = self.compiled(id)?;
            if c.uncertain {
                return Err(Stop::GiveUp);
            }
            let named = |v: &V| {
                v.apply(&mut |x| match x {
                    V::Var(n) if *n >= 0 => Ok(V::Named(*n as u32)),
                    _ => Err(Stop::GiveUp),
                })
            };
            let head = match c.head.len() {
                0 => V::Atom(key.name),
                _ => V::App(key.name, c.head.iter().map(named).collect::<R<Vec<_>>>()?),
            };
            let body = match &c.body {
                Some(b) => named(b)?,
                None => V::Atom(sym::TRUE),
            };
            // ProbLog checks against the clause with its variables as slot numbers.
            let ints = |v: &V| {
                v.apply(&mut |x| match x {
                    V::Named(k) => Ok(V::Var(*k as i64)),
                    x => Ok(x.clone()),
                })
            };
            let head_unifies =
                unless_failed(unify_value(&args[0], &ints(&head)?, &mut Subst::default()))?;
            let body_unifies =
                unless_failed(unify_value(&args[1], &ints(&body)?, &mut Subst::default()))?;
            if head_unifies.is_some() && body_unifies.is_some() {
                out.push(Found {
                    values: vec![head, body],
                    certain: true,
                });
            }
        }
        Ok(out)
    }
}

/// A number `is/2` computes.
#[derive(Clone, Copy)]
enum Num {
    Int(i64),
    Float(f64),
}

impl Num {
    fn float(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(x) => x,
        }
    }
    fn value(self) -> V {
        match self {
            Num::Int(i) => V::Int(i),
            Num::Float(x) => V::Float(x.to_bits()),
        }
    }
    fn compare(&self, other: &Num) -> Option<std::cmp::Ordering> {
        match (self, other) {
            (Num::Int(a), Num::Int(b)) => Some(a.cmp(b)),
            (a, b) => a.float().partial_cmp(&b.float()),
        }
    }
}

fn floor_div(a: i64, b: i64) -> Option<i64> {
    let q = a.checked_div(b)?;
    Some(if (a % b != 0) && ((a < 0) != (b < 0)) {
        q - 1
    } else {
        q
    })
}

fn floor_mod(a: i64, b: i64) -> Option<i64> {
    let r = a.checked_rem(b)?;
    Some(if r != 0 && ((r < 0) != (b < 0)) {
        r + b
    } else {
        r
    })
}

/// `substitute_simple` of a head argument over a clause's final context.
fn slot_value(x: &V, context: &[V]) -> R<V> {
    match x {
        V::Var(n) if *n >= 0 => context.get(*n as usize).cloned().ok_or(Stop::GiveUp),
        _ => Err(Stop::GiveUp),
    }
}

/// `_unify_call_head_single`: a call argument against a head argument; a head variable gets
/// its slot set, bindings of the call's variables go to `source` (and are then dropped, as in
/// ProbLog's `eval_clause`).
fn unify_head(call: &V, head: &V, context: &mut [V], source: &mut Subst) -> R<()> {
    match head {
        V::Var(slot) => {
            let slot = *slot as usize;
            let current = context.get(slot).cloned().ok_or(Stop::GiveUp)?;
            context[slot] = unify_value(call, &current, source)?;
            Ok(())
        }
        _ if call.is_var() => {
            if *call != V::Anon {
                let k = call.key().ok_or(Stop::GiveUp)?;
                let bound = source.get(&k).cloned().unwrap_or(V::Anon);
                let value = unify_value(&bound, head, source)?;
                source.insert(k, value);
            }
            Ok(())
        }
        _ if head.same_signature(call) => {
            if let (V::App(_, a), V::App(_, b)) = (call, head) {
                for (x, y) in a.iter().zip(b) {
                    unify_head(x, y, context, source)?;
                }
            }
            Ok(())
        }
        _ => Err(Stop::Fail),
    }
}
