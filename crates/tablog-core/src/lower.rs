//! Lowering: [`ast::Item`]s → [`ir::program::Program`] clauses.
//!
//! Passes, per item, in order:
//! 1. anonymous variables `_` get unique names, so that step 3 can list them;
//! 2. directives `dynamic`, `unknown/1`, `discontiguous` update the program's declarations
//!    (`consult`/`use_module` are resolved by the loader before this stage);
//! 3. annotated heads become choice goals: `p::h :- b.` ⇒ `h :- b, '$choice'(C, 0, [p], Vars, h).`
//!    and `p1::h1; p2::h2 :- b.` ⇒ one clause per head with `'$choice'(C, I, [p1,p2], Vars, hI)`,
//!    where `Vars` lists every variable of the clause: each ground instance of a probabilistic
//!    clause, body-only variables included, is its own independent choice (ProbLog's semantics);
//! 4. constant probabilities are range-checked (each in [0,1], an AD's sum at most 1);
//! 5. the clause is stored as a relocatable template under its predicate key.

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::program::{ArgKey, ChoiceKind, ChoiceSource, Clause, Program};
use crate::ir::symbol::Interner;
use crate::ir::term::{Cell, PredKey, Template};
use crate::source::Span;
use crate::syntax::ast::{Annotation, Head, Item, Term, TermKind};

/// Tolerance for probability range checks (floating-point sums like 0.1+0.2+0.7).
const PROB_EPS: f64 = 1e-9;

/// Lowers one item into `program`; problems are pushed to `errors`.
/// Whether a name/arity is a builtin or control construct, which programs may not define (the
/// session answers from its builtin registry).
pub type IsBuiltin<'a> = &'a dyn Fn(&str, usize) -> bool;

pub fn lower_item(
    program: &mut Program,
    item: Item,
    is_builtin: IsBuiltin,
    errors: &mut Vec<Diagnostic>,
) {
    match item {
        Item::Directive { goal, span } => lower_directive(program, &goal, span, is_builtin, errors),
        Item::Clause { head, body, span } => {
            let mut counter = 0;
            let head = match head {
                Head::Plain(t) => Head::Plain(name_anonymous(t, &mut counter)),
                Head::Choices(cs) => Head::Choices(
                    cs.into_iter()
                        .map(|mut c| {
                            c.atom = name_anonymous(c.atom, &mut counter);
                            c.annotation = match c.annotation {
                                Annotation::Value(t) => {
                                    Annotation::Value(name_anonymous(t, &mut counter))
                                }
                                Annotation::Tunable { init, args } => Annotation::Tunable {
                                    init: name_anonymous(init, &mut counter),
                                    args: args
                                        .into_iter()
                                        .map(|a| name_anonymous(a, &mut counter))
                                        .collect(),
                                },
                                Annotation::Decision => Annotation::Decision,
                            };
                            c
                        })
                        .collect(),
                ),
            };
            let body = body.map(|b| name_anonymous(b, &mut counter));
            lower_clause(program, head, body, span, is_builtin, errors);
        }
    }
}

/// Names every `_` of `term` apart (`_#1`, `_#2`, ... in reading order), walking it with an
/// explicit stack: no recursion on the term's depth.
fn name_anonymous(mut term: Term, counter: &mut u32) -> Term {
    let mut stack: Vec<&mut Term> = vec![&mut term];
    while let Some(t) = stack.pop() {
        match &mut t.kind {
            TermKind::Var(v) if v == "_" => {
                *counter += 1;
                *v = format!("_#{counter}");
            }
            TermKind::Compound(_, args) => stack.extend(args.iter_mut().rev()),
            _ => {}
        }
    }
    term
}

fn lower_directive(
    program: &mut Program,
    goal: &Term,
    span: Span,
    is_builtin: IsBuiltin,
    errors: &mut Vec<Diagnostic>,
) {
    match goal.callable() {
        Some(("dynamic", [specs])) => {
            for spec in conjuncts(specs) {
                match pred_spec(spec) {
                    Some((name, arity)) => {
                        let key = PredKey {
                            name: program.interner.intern(name),
                            arity,
                        };
                        program.dynamic.insert(key);
                    }
                    None => errors.push(
                        Diagnostic::new(
                            ErrorClass::ParseError,
                            "tablog::lower::dynamic",
                            "expected a predicate indicator",
                        )
                        .at(spec.span, "not `name/arity`")
                        .help("write `:- dynamic name/arity.`"),
                    ),
                }
            }
        }
        Some((
            "discontiguous" | "set_prolog_flag" | "style_check" | "table" | "ensure_loaded",
            _,
        )) => {}
        // The session loads `sqlite_load/1,2` before lowering; other arities land here.
        Some(("sqlite_load", _)) => errors.push(
            Diagnostic::new(
                ErrorClass::CallModeError,
                "tablog::lower::db",
                "sqlite_load takes a database file, or a file and a table name",
            )
            .at(span, "loads an SQLite database")
            .help("write `:- sqlite_load('file.db').` or `:- sqlite_load('file.db', table).`"),
        ),
        Some(("assertz" | "assert", [clause])) => {
            if let Some(item) = crate::syntax::ast::classify(clause.clone(), errors) {
                lower_item(program, item, is_builtin, errors);
            }
        }
        Some(("unknown", [mode])) => match mode.callable() {
            Some(("fail", [])) => program.unknown_fail = true,
            Some(("error", [])) => program.unknown_fail = false,
            _ => errors.push(
                Diagnostic::new(
                    ErrorClass::InvalidValue,
                    "tablog::lower::unknown",
                    "unknown/1 takes `fail` or `error`",
                )
                .at(mode.span, "unsupported mode"),
            ),
        },
        _ => errors.push(
            Diagnostic::new(
                ErrorClass::UnsupportedFeature,
                "tablog::lower::directive",
                "unsupported directive",
            )
            .at(span, "this directive is not understood")
            .help("supported: use_module/1, consult/1, dynamic/1, unknown/1, discontiguous/1"),
        ),
    }
}

/// The items of `a, b, c` or of a list `[a, b, c]`.
fn conjuncts(t: &Term) -> Vec<&Term> {
    match t.callable() {
        Some(("," | ".", [a, b])) => {
            let mut v = conjuncts(a);
            v.extend(conjuncts(b));
            v
        }
        Some(("[]", [])) => Vec::new(),
        _ => vec![t],
    }
}

fn pred_spec(t: &Term) -> Option<(&str, u32)> {
    match t.callable() {
        Some(("/", [n, a])) => match (&n.kind, &a.kind) {
            (TermKind::Atom(name), TermKind::Int(arity)) if *arity >= 0 => {
                Some((name, *arity as u32))
            }
            _ => None,
        },
        _ => None,
    }
}

fn lower_clause(
    program: &mut Program,
    head: Head,
    body: Option<Term>,
    span: Span,
    is_builtin: IsBuiltin,
    errors: &mut Vec<Diagnostic>,
) {
    let (head, body) = match head {
        Head::Plain(h) => {
            let (h, b) = aggregate_to_call(h, body);
            (Head::Plain(h), b)
        }
        other => (other, body),
    };
    if let Some(b) = &body {
        check_body(b, errors);
    }
    match head {
        Head::Plain(h) => store(program, &h, body.as_ref(), span, is_builtin, errors),
        Head::Choices(choices) => {
            // Fixed probabilities may sit beside `t(...)` heads (they keep their value while
            // the tunable heads share the rest, as in ProbLog); decisions stand alone.
            let decisions = choices
                .iter()
                .filter(|c| matches!(c.annotation, Annotation::Decision))
                .count();
            let tunable = choices
                .iter()
                .any(|c| matches!(c.annotation, Annotation::Tunable { .. }));
            let kind = match (decisions, tunable) {
                (0, true) => ChoiceKind::Tunable,
                (0, false) => ChoiceKind::Probabilistic,
                _ => ChoiceKind::Decision,
            };
            if decisions > 0 && decisions < choices.len() {
                errors.push(
                    Diagnostic::new(
                        ErrorClass::ParseError,
                        "tablog::lower::mixed_annotations",
                        "an annotated disjunction mixes kinds of annotation",
                    )
                    .at(span, "decisions `?` beside other heads in one disjunction")
                    .help(
                        "a decision is a head of its own: write `?::a; ?::b.` or separate clauses",
                    ),
                );
                return;
            }
            check_probabilities(&choices, span, errors);
            let cid = program.choices.len() as u32;
            let mut var_names = Vec::new();
            for c in &choices {
                collect_vars(&c.atom, &mut var_names);
            }
            // Head variables and those the body binds; an annotation's own (`t(_)`) stay free.
            let mut bound = var_names.clone();
            for c in &choices {
                annotation_terms(&c.annotation)
                    .into_iter()
                    .for_each(|t| collect_vars(t, &mut var_names));
            }
            if let Some(b) = &body {
                collect_bindable_vars(b, &mut bound);
                collect_vars(b, &mut var_names);
            }
            let must_be_ground = (0..var_names.len() as u32)
                .filter(|&i| bound.contains(&var_names[i as usize]))
                .collect();
            program.choices.push(std::sync::Arc::new(ChoiceSource {
                kind,
                span,
                heads: choices.iter().map(|c| c.span).collect(),
                must_be_ground,
                var_names: var_names.clone(),
            }));
            let at = |s: Span, kind| Term { span: s, kind };
            let vars: Vec<Term> = var_names
                .iter()
                .map(|v| at(span, TermKind::Var(v.clone())))
                .collect();
            let probs: Vec<Term> = choices
                .iter()
                .map(|c| match &c.annotation {
                    Annotation::Value(t) => t.clone(),
                    Annotation::Tunable { init, .. } => init.clone(),
                    Annotation::Decision => Term::atom(c.span, "?"),
                })
                .collect();
            let prob_list = crate::syntax::ast::list_term(span, probs, None);
            let var_list = crate::syntax::ast::list_term(span, vars, None);
            for (i, c) in choices.iter().enumerate() {
                let goal = at(
                    c.span,
                    TermKind::Compound(
                        "$choice".into(),
                        vec![
                            at(span, TermKind::Int(cid as i64)),
                            at(span, TermKind::Int(i as i64)),
                            prob_list.clone(),
                            var_list.clone(),
                            c.atom.clone(),
                        ],
                    ),
                );
                let full_body = match &body {
                    Some(b) => at(
                        b.span,
                        TermKind::Compound(",".into(), vec![b.clone(), goal]),
                    ),
                    None => goal,
                };
                store(program, &c.atom, Some(&full_body), span, is_builtin, errors);
            }
        }
    }
}

/// `p(G1, .., agg<X>, .., Gn) :- B.` ⇒ `p(G1, .., R, .., Gn) :- '$aggregate'(agg, X, [G1, .., Gn], B, R).`
/// A scoped head `s:p(.., agg<X>, ..)` (library(scope)) aggregates the same way inside its scope.
fn aggregate_to_call(head: Term, body: Option<Term>) -> (Term, Option<Term>) {
    let TermKind::Compound(name, args) = &head.kind else {
        return (head, body);
    };
    if name == ":" && args.len() == 2 {
        let (inner, body) = aggregate_to_call(args[1].clone(), body);
        let kind = TermKind::Compound(name.clone(), vec![args[0].clone(), inner]);
        return (
            Term {
                span: head.span,
                kind,
            },
            body,
        );
    }
    let Some(pos) = args.iter().position(|a| a.is_functor("$agg", 2)) else {
        return (head, body);
    };
    let span = head.span;
    let result = Term {
        span,
        kind: TermKind::Var("_Aggregate#".into()),
    };
    let TermKind::Compound(_, agg) = &args[pos].kind else {
        return (head, body);
    };
    let group: Vec<Term> = args
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != pos)
        .map(|(_, a)| a.clone())
        .collect();
    let mut new_args = args.clone();
    new_args[pos] = result.clone();
    let body = body.unwrap_or_else(|| Term::atom(span, "true"));
    let call = Term {
        span: body.span,
        kind: TermKind::Compound(
            "$aggregate".into(),
            vec![
                agg[0].clone(),
                agg[1].clone(),
                crate::syntax::ast::list_term(span, group, None),
                body,
                result,
            ],
        ),
    };
    (
        Term {
            span,
            kind: TermKind::Compound(name.clone(), new_args),
        },
        Some(call),
    )
}

fn annotation_terms(a: &Annotation) -> Vec<&Term> {
    match a {
        Annotation::Value(t) => vec![t],
        Annotation::Tunable { init, args } => std::iter::once(init).chain(args.iter()).collect(),
        Annotation::Decision => vec![],
    }
}

fn check_probabilities(
    choices: &[crate::syntax::ast::Choice],
    span: Span,
    errors: &mut Vec<Diagnostic>,
) {
    let mut total = 0.0;
    let mut all_known = true;
    for c in choices {
        let term = match &c.annotation {
            Annotation::Value(t) => t,
            Annotation::Tunable { init, .. } => init,
            Annotation::Decision => continue,
        };
        match constant_value(term) {
            Some(p) if !(-PROB_EPS..=1.0 + PROB_EPS).contains(&p) || p.is_nan() => {
                errors.push(
                    Diagnostic::new(
                        ErrorClass::InvalidValue,
                        "tablog::lower::probability_range",
                        format!("probability {p} is not in [0, 1]"),
                    )
                    .at(term.span, "out of range")
                    .help("a probability must lie between 0 and 1"),
                );
                return;
            }
            Some(p) => total += p,
            None => all_known = false,
        }
    }
    if all_known && choices.len() > 1 && total > 1.0 + PROB_EPS {
        errors.push(
            Diagnostic::new(
                ErrorClass::InvalidValue,
                "tablog::lower::ad_mass",
                format!(
                    "the probabilities of this annotated disjunction sum to {total}, more than 1"
                ),
            )
            .at(span, "annotated disjunction")
            .help("the heads are mutually exclusive: their probabilities may sum to at most 1"),
        );
    }
}

/// Value of a constant arithmetic expression (`0.3`, `1/3`, `1-0.2`), if it is one.
fn constant_value(t: &Term) -> Option<f64> {
    match &t.kind {
        TermKind::Int(i) => Some(*i as f64),
        TermKind::Float(x) => Some(*x),
        TermKind::Compound(f, args) => {
            let v: Vec<f64> = args.iter().map(constant_value).collect::<Option<_>>()?;
            match (f.as_str(), v.as_slice()) {
                ("/", [a, b]) if *b != 0.0 => Some(a / b),
                ("*", [a, b]) => Some(a * b),
                ("+", [a, b]) => Some(a + b),
                ("-", [a, b]) => Some(a - b),
                ("-", [a]) => Some(-a),
                _ => None,
            }
        }
        _ => None,
    }
}

/// Every goal of a body must be callable (an explicit stack: a body of many conjuncts is
/// nested as deep).
fn check_body(body: &Term, errors: &mut Vec<Diagnostic>) {
    let mut stack = vec![body];
    while let Some(body) = stack.pop() {
        match &body.kind {
            TermKind::Int(_) | TermKind::Float(_) | TermKind::Str(_) => errors.push(
                Diagnostic::new(
                    ErrorClass::TypeError,
                    "tablog::lower::body",
                    "a clause body goal must be callable",
                )
                .at(body.span, "not a goal")
                .help("body goals are atoms, compound terms or variables"),
            ),
            TermKind::Compound(f, args)
                if matches!(f.as_str(), "," | ";" | "->" | "*->") && args.len() == 2 =>
            {
                stack.push(&args[1]);
                stack.push(&args[0]);
            }
            TermKind::Compound(f, args)
                if matches!(f.as_str(), "\\+" | "not") && args.len() == 1 =>
            {
                stack.push(&args[0])
            }
            _ => reject_choice_goals(body, errors),
        }
    }
}

/// `'$choice'/5` is the goal lowering writes for annotated clauses (pass 3), whose arguments
/// name the lowered clause: a body may not hold one, neither as a goal nor as a term that a
/// meta-call (`call/N`, `findall/3`, ...) could run. As a head it is refused by [`store`]; one
/// built at run time is refused by the engine (`tablog::ground::reserved_choice`).
fn reject_choice_goals(t: &Term, errors: &mut Vec<Diagnostic>) {
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        let TermKind::Compound(f, args) = &t.kind else {
            continue;
        };
        if f == "$choice" && args.len() == 5 {
            errors.push(
                Diagnostic::new(
                    ErrorClass::UserError,
                    "tablog::lower::reserved_choice",
                    "'$choice'/5 is internal to tablog and cannot be used in a program",
                )
                .at(t.span, "reserved goal")
                .help("write the probabilistic clause itself, e.g. `0.5::p :- body.`, instead of its lowered choice goal"),
            );
            continue;
        }
        stack.extend(args.iter().rev());
    }
}

/// The variables of a body that its execution can bind: all but those only inside `\+ G`,
/// `not(G)`, or the template and goal of `findall/3`, `all/3`, `all_or_none/3`, `forall/2`.
fn collect_bindable_vars(t: &Term, out: &mut Vec<String>) {
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        match t.callable() {
            Some(("\\+" | "not", [_])) | Some(("forall", [_, _])) => {}
            Some(("findall" | "all" | "all_or_none", [_, _, result])) => collect_vars(result, out),
            Some(("," | ";" | "->" | "*->", [a, b])) => {
                stack.push(b);
                stack.push(a);
            }
            _ => collect_vars(t, out),
        }
    }
}

/// The variables of `t` in reading order, each once (an explicit stack, no recursion).
fn collect_vars(t: &Term, out: &mut Vec<String>) {
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        match &t.kind {
            TermKind::Var(v) if !out.contains(v) => out.push(v.clone()),
            TermKind::Compound(_, args) => stack.extend(args.iter().rev()),
            _ => {}
        }
    }
}

fn store(
    program: &mut Program,
    head: &Term,
    body: Option<&Term>,
    span: Span,
    is_builtin: IsBuiltin,
    errors: &mut Vec<Diagnostic>,
) {
    // A negative head `\+ a` is a clause of `'$neg'(a)`: whenever it holds, `a` is false.
    let negated;
    let head = match head.callable() {
        Some(("\\+", [atom])) if atom.callable().is_some() => {
            if let Some((n, a)) = atom.callable() {
                let key = PredKey {
                    name: program.interner.intern(n),
                    arity: a.len() as u32,
                };
                program.negated.insert(key);
            }
            negated = Term {
                span: head.span,
                kind: TermKind::Compound("$neg".into(), vec![atom.clone()]),
            };
            &negated
        }
        _ => head,
    };
    let Some((name, args)) = head.callable() else {
        return;
    };
    if is_builtin(name, args.len()) || name == "$choice" {
        errors.push(
            Diagnostic::new(
                ErrorClass::UserError,
                "tablog::lower::redefine_builtin",
                format!("cannot redefine built-in {name}/{}", args.len()),
            )
            .at(head.span, "built-in predicate")
            .help("choose another name for this predicate"),
        );
        return;
    }
    let mut builder = TemplateBuilder::new(&mut program.interner);
    let head_cell = builder.cell(head);
    let head_root = builder.template.root_of(head_cell);
    let body_root = body.map(|b| {
        let c = builder.cell(b);
        builder.template.root_of(c)
    });
    let nvars = builder.vars.len() as u32;
    let template = builder.finish();
    let mut goal_spans = Vec::new();
    if let (Some(b), Some(root)) = (body, body_root) {
        subterm_spans(b, root, &template, &mut goal_spans);
    }
    // The requests (`query(T)`, `evidence(T, V)`, `utility(T, R)`) keep their arguments'
    // spans too: an error about the requested term points at it.
    if matches!(name, "query" | "evidence" | "utility") {
        subterm_spans(head, head_root, &template, &mut goal_spans);
    }
    goal_spans.sort_unstable_by_key(|&(at, _)| at);
    let key = PredKey {
        name: program.interner.intern(name),
        arity: args.len() as u32,
    };
    let first_arg = match template.cells[head_root as usize] {
        Cell::Functor(_, n) if n > 0 => {
            ArgKey::of(template.cells[head_root as usize + 1], &template.cells)
        }
        _ => None,
    };
    program.add_clause(
        key,
        Clause {
            template,
            head: head_root,
            body: body_root,
            nvars,
            span,
            first_arg,
            goal_spans,
        },
    );
}

/// The span of every compound and atom of `t` (whose root cell is at `at` in `template`), by
/// the index of its root cell: a compound's header, an atom's argument slot.
fn subterm_spans(t: &Term, at: u32, template: &Template, out: &mut Vec<(u32, Span)>) {
    let mut stack = vec![(t, at)];
    while let Some((t, at)) = stack.pop() {
        match &t.kind {
            TermKind::Atom(_) => out.push((at, t.span)),
            TermKind::Compound(_, args) => {
                out.push((at, t.span));
                for (k, a) in args.iter().enumerate() {
                    let slot = at + 1 + k as u32;
                    match template.cells.get(slot as usize) {
                        Some(Cell::Ref(h)) if matches!(a.kind, TermKind::Compound(..)) => {
                            stack.push((a, *h))
                        }
                        Some(Cell::Atom(_)) => stack.push((a, slot)),
                        _ => {}
                    }
                }
            }
            _ => {}
        }
    }
}

/// Builds a [`Template`] from surface terms, numbering variables by first occurrence.
pub struct TemplateBuilder<'a> {
    interner: &'a mut Interner,
    pub template: Template,
    pub vars: Vec<String>,
}

impl<'a> TemplateBuilder<'a> {
    pub fn new(interner: &'a mut Interner) -> TemplateBuilder<'a> {
        TemplateBuilder {
            interner,
            template: Template::default(),
            vars: Vec::new(),
        }
    }

    pub fn finish(mut self) -> Template {
        self.template.var_names = self.vars.iter().map(|v| self.interner.intern(v)).collect();
        self.template
    }

    /// The cell standing for `t` in an argument slot (compounds are appended, then referenced).
    pub fn cell(&mut self, t: &Term) -> Cell {
        match &t.kind {
            TermKind::Var(v) => {
                let n = if v == "_" {
                    self.vars.push(format!("_#{}", self.vars.len()));
                    self.vars.len() - 1
                } else {
                    match self.vars.iter().position(|x| x == v) {
                        Some(n) => n,
                        None => {
                            self.vars.push(v.clone());
                            self.vars.len() - 1
                        }
                    }
                };
                Cell::Var(n as u32)
            }
            TermKind::Atom(a) => Cell::Atom(self.interner.intern(a)),
            TermKind::Int(i) => Cell::Int(*i),
            TermKind::Float(x) => Cell::Float(*x),
            TermKind::Str(s) => Cell::Str(self.interner.intern(s)),
            TermKind::Compound(f, args) => {
                let header = self.template.cells.len();
                let f = self.interner.intern(f);
                self.template
                    .cells
                    .push(Cell::Functor(f, args.len() as u32));
                self.template
                    .cells
                    .extend(std::iter::repeat_n(Cell::Int(0), args.len()));
                for (k, a) in args.iter().enumerate() {
                    let c = self.cell(a);
                    self.template.cells[header + 1 + k] = c;
                }
                Cell::Ref(header as u32)
            }
        }
    }
}
