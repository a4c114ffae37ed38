//! Learning from interpretations: a program with `t(...)::` parameters + examples → learned
//! parameters, by ProbLog 2.3's EM.
//!
//! 1. **Parameters.** Every tunable head of a clause is a parameter (`t(_, X)::` keys it by the
//!    values of `X`). Start values: `t(p)` is `p`; `t(_)` is drawn exactly as ProbLog draws it
//!    (per clause of the model, in order, from Python's Mersenne Twister: `-s N` gives
//!    `problog lfi -s N`'s start).
//! 2. **One ground program, one circuit** for all examples: the program is grounded once for the
//!    union of all observed atoms and compiled once. Per distinct example (identical examples
//!    are counted, not repeated) its evidence conjunction `E_x` is built in the same BDD, and per
//!    tunable clause instance relevant to it the roots `body ∧ E_x` and `head_i ∧ body ∧ E_x`.
//!    Relevant, as in ProbLog's own grounding of each example, means met while grounding the
//!    example's atoms, on failed branches too: grounding records which tables each table
//!    called and which choices it reached ([`CallGraph`](crate::ground::ground_program::CallGraph)).
//!    Modules: [`instances`] (the ground tunable clauses), [`plan`] (the roots per example),
//!    [`em`] (weights, expected counts, the M step).
//! 3. **EM.** The roots are flattened into one circuit ([`Flat`]); every iteration evaluates
//!    all of them in one sweep with the current parameters (the log-probability semiring), giving `P(body | e)` and
//!    `P(head_i ∧ body | e)` per instance; a parameter becomes Σ counts(head ∧ body) / Σ
//!    counts(body) (kept when no example makes its body possible), ADs are normalised
//!    (`--normalize`, the default), and iteration stops as ProbLog's does: after `-n` rounds, or
//!    when the sum of the log-parameters improves by less than `-d`.
//!
//! Parameters are keyed as ProbLog keys them: by the variables of the clause's last head's
//! annotation, bound by the head or the body; fixed heads beside tunable ones keep their
//! probability and the tunable ones share the rest.
//!
//! The counts follow ProbLog's estimator exactly, including its treatment of AD heads: a head
//! counts only when its arguments are among those of the heads the example reaches, and the
//! rule's body counts once per such head (so without normalisation a propositional AD's
//! weights come out divided by its number of heads, as in ProbLog). The one difference: the
//! reported score is the true log-likelihood `Σ log P(e)` (ProbLog's is altered by its
//! evidence propagation).

mod em;
pub mod examples;
mod instances;
pub mod model_text;
mod plan;

use crate::circuit::{self, CompileOptions};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate::flat::Flat;
use crate::ground::ground_program::{Lit, NodeId};
use crate::ground::{self, GroundOptions};
use crate::session::Session;
use crate::syntax::ast;
use em::{expected_counts, head_probabilities, level_weights, log_values, Params};
use examples::Example;
use instances::add_unused_tunables;
pub use model_text::Parameter;
use plan::{plan_example, RootSet};
use rustc_hash::FxHashMap;

#[derive(Clone, Debug)]
pub struct LfiOptions {
    /// Maximum number of EM iterations (`-n`).
    pub max_iter: usize,
    /// Minimum improvement of the convergence score (`-d`).
    pub min_improv: f64,
    /// Seed of the random start values (`-s`).
    pub seed: u64,
    /// Normalise the weights of each tunable AD to the mass it may take (`--normalize`).
    pub normalize: bool,
    pub ground: GroundOptions,
    pub compile: CompileOptions,
    /// Told each EM iteration's number and log-likelihood (a progress bar).
    pub progress: Option<crate::sample::Observer<(usize, f64)>>,
}

impl Default for LfiOptions {
    fn default() -> Self {
        LfiOptions {
            max_iter: 10_000,
            min_improv: 1e-10,
            seed: 0,
            normalize: true,
            ground: GroundOptions::default(),
            compile: CompileOptions::default(),
            progress: None,
        }
    }
}

/// One tunable head, in ProbLog's order of parameters.
#[derive(Clone, Debug)]
pub struct Tunable {
    /// The choice source (clause) and the head's index in it.
    pub source: u32,
    pub index: u32,
    /// The annotation `t(...)` and the head atom as written.
    pub annotation: ast::Term,
    pub atom: ast::Term,
    /// Variables that key the parameter: those of the clause's last head's `t(_, X, ...)`,
    /// as in ProbLog.
    pub key_vars: Vec<String>,
    /// ProbLog's key, element by element: a key variable's value or a term written in the
    /// last head's annotation.
    pub key_layout: Vec<KeyPart>,
    /// This head's own `t(_, X, ...)` arguments after the first, which name a keyed
    /// parameter position by position against `key_layout` (`t(_,1)::c(1)`).
    pub name_vars: Vec<Option<String>>,
    /// The clause's variables, in the order of a ground instance's variable list.
    pub clause_vars: Vec<String>,
    pub start: f64,
    /// The mass the clause's tunable heads share: 1 minus its fixed heads' probabilities.
    pub available: f64,
    /// Span of the whole clause and of the annotation, for the learned program's text.
    pub clause_span: crate::source::Span,
}

/// One element of ProbLog's parameter key.
#[derive(Clone, Debug)]
pub enum KeyPart {
    /// The value of key variable `i` (an index into `Tunable::key_vars`).
    Var(usize),
    /// A term written in the annotation (`a` in `t(_, a, X)`).
    Written(String),
}

/// The learned parameters.
#[derive(Clone, Debug)]
pub struct Learned {
    pub tunables: Vec<Tunable>,
    /// Per tunable: its parameters in order of first appearance (one with an empty key for an
    /// unkeyed parameter).
    pub values: Vec<Vec<Parameter>>,
    pub log_likelihood: f64,
    pub iterations: usize,
    /// Distinct examples, and the examples skipped in the last iteration because their
    /// evidence is impossible (numbers from 1, in the order given).
    pub distinct_examples: usize,
    pub ignored_examples: Vec<usize>,
}

impl Learned {
    /// `(name, value)` per parameter, named as ProbLog names them (`t(_,blue)::likes(X,blue)`).
    pub fn named(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for (t, vals) in self.tunables.iter().zip(&self.values) {
            for p in vals {
                out.push((model_text::parameter_name(t, &p.key), p.value));
            }
        }
        out
    }
}

/// Whether the run's interrupt flag (`CompileOptions::interrupt`) was raised.
fn interrupted(options: &LfiOptions) -> bool {
    options
        .compile
        .interrupt
        .as_ref()
        .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
}

/// Learns the parameters of the session's program from the examples.
pub fn learn(
    session: &Session,
    model_file: crate::source::FileId,
    examples: &[Example],
    options: &LfiOptions,
) -> Result<Learned, Vec<Diagnostic>> {
    let tunables = tunables(session, model_file, options.seed)?;
    let given = examples;
    let examples = infer_ad_values(&tunables, examples);
    let (distinct, origin) = distinct_examples(examples);
    let (atoms, atom_index) = observed_atoms(&distinct);
    let queries: String = atoms.iter().map(|a| format!("query({a}).\n")).collect();
    let examples_file = crate::source::FileId(session.sources.len() as u32);
    let mut grounded = session.with_facts("<examples>", &queries)?;
    let ground_options = GroundOptions {
        record_calls: true,
        ..options.ground.clone()
    };
    let (mut gp, _) = ground::ground(
        &grounded.program,
        grounded.builtins(),
        &ground_options,
        options.compile.interrupt.as_deref(),
    )
    .map_err(|ds| at_examples(ds, examples_file, &queries, &atoms, given))?;
    grounded.timings = Default::default();
    let model_queries = gp.queries.len() - atoms.len();
    let atom_lits: Vec<Option<Lit>> = gp.queries[model_queries..].iter().map(|t| t.lit).collect();
    let atom_tables: Vec<Option<u32>> = match &gp.call_graph {
        Some(g) => g.query_tables[model_queries..].to_vec(),
        None => vec![None; atom_lits.len()],
    };
    add_unused_tunables(&mut gp);
    // The tunable instances' bodies may use any atom: compile them all.
    let compile_options = circuit::CompileOptions {
        every_atom: true,
        ..options.compile.clone()
    };
    let mut circuit = circuit::compile(&gp, &compile_options)?;
    let instances = instances::instances(&gp, &tunables)?;
    let mut roots = RootSet::default();
    let base_evidence = circuit.evidence;
    let mut plans = Vec::with_capacity(distinct.len());
    for (example, count) in &distinct {
        let plan = plan_example(
            &gp,
            &mut circuit.bdd,
            &circuit.node_bdd,
            base_evidence,
            example,
            &atom_index,
            &atom_lits,
            &atom_tables,
            &instances,
            &mut roots,
        )
        .map_err(|_| budget_error())?;
        plans.push((plan, *count));
    }
    let flat = Flat::new(&circuit, &roots.list);
    let mut params = Params::new(&tunables);
    let mut log_likelihood = 0.0;
    let mut iterations = 0;
    let mut ignored = Vec::new();
    let (mut delta, mut previous) = (1000.0f64, -1e10f64);
    // Fixed over the iterations: each instance's parameter key, each choice node's level.
    let keys: Vec<String> = instances
        .iter()
        .map(|inst| model_text::key_string(&inst.key))
        .collect();
    let level_of: FxHashMap<NodeId, usize> = circuit
        .vars
        .iter()
        .enumerate()
        .map(|(l, v)| (v.node, l))
        .collect();
    while iterations < options.max_iter && (delta < 0.0 || delta > options.min_improv) {
        iterations += 1;
        if interrupted(options) {
            return Err(vec![Diagnostic::new(
                crate::diagnostics::ErrorClass::CompilationLimit,
                "tablog::lfi::interrupted",
                format!("learning was interrupted in iteration {iterations}"),
            )]);
        }
        let probs = head_probabilities(&instances, &keys, &params);
        let weights = level_weights(&circuit.vars, &level_of, &instances, &probs, &[]);
        let values = log_values(&flat, &weights);
        // An example that met only some heads of an AD whose weights sum to more than 1 is
        // evaluated without the others, as ProbLog's own ground program of it has them not.
        let over_full: Vec<bool> = probs
            .iter()
            .map(|p| p.iter().sum::<f64>() > 1.0 + 1e-12)
            .collect();
        let own_values: Vec<Option<Vec<f64>>> = plans
            .iter()
            .map(|(plan, _)| {
                let absent: Vec<&(usize, Vec<NodeId>)> =
                    plan.absent.iter().filter(|(i, _)| over_full[*i]).collect();
                (!absent.is_empty()).then(|| {
                    let w = level_weights(&circuit.vars, &level_of, &instances, &probs, &absent);
                    log_values(&flat, &w)
                })
            })
            .collect();
        let (counts, ll, skipped) =
            expected_counts(&plans, &values, &own_values, &instances, &keys, &probs);
        log_likelihood = ll;
        ignored = skipped;
        if let Some(progress) = &options.progress {
            (progress.0)((iterations, ll));
        }
        let score = params.update(&counts);
        if options.normalize {
            params.normalize(&tunables);
        }
        delta = score - previous;
        previous = score;
    }
    let key_terms = keys.iter().zip(instances.iter().map(|i| i.key.as_slice()));
    // A keyed parameter no example reaches keeps its (normalised) start, under its unkeyed
    // name, as in ProbLog.
    let values = model_text::parameters(params.values, key_terms);
    Ok(Learned {
        tunables,
        values,
        log_likelihood,
        iterations,
        distinct_examples: distinct.len(),
        ignored_examples: (0..origin.len())
            .filter(|&i| ignored.contains(&origin[i]))
            .map(|i| i + 1)
            .collect(),
    })
}

/// A grounding error at one of the examples' atoms (an undefined predicate, say) points into
/// the query text written for them: say instead which atom it is and which example (counted
/// from 1, in the file's order) first observes it.
fn at_examples(
    diagnostics: Vec<Diagnostic>,
    file: crate::source::FileId,
    queries: &str,
    atoms: &[String],
    examples: &[Example],
) -> Vec<Diagnostic> {
    diagnostics
        .into_iter()
        .map(|mut d| {
            let Some(span) = d.span.filter(|s| s.file == file) else {
                return d;
            };
            let line = queries
                .get(..span.start as usize)
                .map_or(0, |t| t.matches('\n').count());
            let Some(atom) = atoms.get(line) else {
                return d;
            };
            let first = examples.iter().enumerate().find_map(|(i, e)| {
                let k = e.atoms.iter().position(|(a, _)| a == atom)?;
                Some((i, e.spans.get(k).copied()))
            });
            d.message = match first {
                Some((i, _)) => format!("{} (`{atom}`, observed in example {})", d.message, i + 1),
                None => format!("{} (`{atom}`, observed in the examples)", d.message),
            };
            // The example file's line where the atom is observed, when it was read from one.
            match first.and_then(|(_, span)| span) {
                Some(span) => {
                    d.span = Some(span);
                    d.label = "observed here".into();
                }
                None => {
                    d.span = None;
                    d.label.clear();
                }
            }
            d
        })
        .collect()
}

/// The distinct examples with their multiplicity, in first-seen order, and for each given
/// example the index of its distinct one.
fn distinct_examples(examples: Vec<Example>) -> (Vec<(Example, f64)>, Vec<usize>) {
    let mut distinct: Vec<(Example, f64)> = Vec::new();
    let mut origin = Vec::with_capacity(examples.len());
    let mut index_of: FxHashMap<Example, usize> = FxHashMap::default();
    for e in examples {
        let i = match index_of.get(&e) {
            Some(&i) => {
                distinct[i].1 += 1.0;
                i
            }
            None => {
                index_of.insert(e.clone(), distinct.len());
                distinct.push((e, 1.0));
                distinct.len() - 1
            }
        };
        origin.push(i);
    }
    (distinct, origin)
}

/// Every atom the examples observe, in first-seen order, and each one's index: the program is
/// grounded once for all of them.
fn observed_atoms(distinct: &[(Example, f64)]) -> (Vec<String>, FxHashMap<String, usize>) {
    let mut atoms: Vec<String> = Vec::new();
    let mut atom_index: FxHashMap<String, usize> = FxHashMap::default();
    for (e, _) in distinct {
        for (a, _) in &e.atoms {
            if !atom_index.contains_key(a) {
                atom_index.insert(a.clone(), atoms.len());
                atoms.push(a.clone());
            }
        }
    }
    (atoms, atom_index)
}

fn budget_error() -> Vec<Diagnostic> {
    vec![Diagnostic::new(
        ErrorClass::CompilationLimit,
        "tablog::lfi::node_budget",
        "the examples' circuits exceed the node budget",
    )]
}

/// The tunable heads of the model file, in clause order, with ProbLog's start values.
fn tunables(
    session: &Session,
    model_file: crate::source::FileId,
    seed: u64,
) -> Result<Vec<Tunable>, Vec<Diagnostic>> {
    let mut rng = crate::pyrandom::PyRandom::new(seed);
    let mut out = Vec::new();
    let Some((_, ast)) = session.asts.iter().find(|(f, _)| *f == model_file) else {
        return Ok(out);
    };
    for item in &ast.items {
        let choices = match item {
            ast::Item::Clause {
                head: ast::Head::Plain(h),
                ..
            } if h.is_functor("query", 1) => continue,
            ast::Item::Clause {
                head: ast::Head::Choices(c),
                ..
            } => c.as_slice(),
            _ => &[],
        };
        let span = match item {
            ast::Item::Clause { span, .. } | ast::Item::Directive { span, .. } => *span,
        };
        // ProbLog draws one more number than there are random starts, for every clause.
        let (mut prior, mut fixed) = (0.0, 0.0);
        let mut random_heads = 0;
        for c in choices {
            match &c.annotation {
                ast::Annotation::Tunable { init, .. } => match number(init) {
                    Some(p) => prior += p,
                    None => random_heads += 1,
                },
                ast::Annotation::Value(p) => fixed += number(p).unwrap_or(0.0),
                ast::Annotation::Decision => {}
            }
        }
        let draws: Vec<f64> = (0..=random_heads).map(|_| rng.random()).collect();
        let norm = (1.0 - prior - fixed) / draws.iter().sum::<f64>();
        let mut pool: Vec<f64> = draws.iter().map(|r| r * norm).collect();
        let Some(source) = session.program.choices.iter().position(|s| s.span == span) else {
            continue;
        };
        // ProbLog keys every head of a clause by its *last* head's annotation arguments that
        // are neither numbers nor `_` (so `t(_,X)::c(X); t(_)::b(X)` has one unkeyed
        // parameter per head); the variables among them take the instance's values.
        let (mut key_vars, mut key_layout) = (Vec::new(), Vec::new());
        if let Some(ast::Annotation::Tunable { init, args }) = choices.last().map(|c| &c.annotation)
        {
            for a in std::iter::once(init).chain(args) {
                match (&a.kind, named_var(a)) {
                    (_, Some(v)) => {
                        key_layout.push(KeyPart::Var(key_vars.len()));
                        key_vars.push(v);
                    }
                    (
                        ast::TermKind::Var(_)
                        | ast::TermKind::Int(_)
                        | ast::TermKind::Float(_)
                        | ast::TermKind::Str(_),
                        None,
                    ) => {}
                    _ => key_layout.push(KeyPart::Written(examples::canonical(a))),
                }
            }
        }
        for (index, c) in choices.iter().enumerate() {
            let ast::Annotation::Tunable { init, args } = &c.annotation else {
                continue;
            };
            let start = match number(init) {
                Some(p) => p,
                None => pool.pop().expect("one draw per random start"),
            };
            let name_vars = args.iter().map(named_var).collect();
            let annotation = ast::Term {
                span: c.span,
                kind: ast::TermKind::Compound(
                    "t".into(),
                    std::iter::once(init.clone())
                        .chain(args.iter().cloned())
                        .collect(),
                ),
            };
            out.push(Tunable {
                source: source as u32,
                index: index as u32,
                annotation,
                atom: c.atom.clone(),
                key_vars: key_vars.clone(),
                key_layout: key_layout.clone(),
                name_vars,
                clause_vars: session.program.choices[source].var_names.clone(),
                start,
                available: 1.0 - fixed,
                clause_span: span,
            });
        }
    }
    Ok(out)
}

/// The name of a variable that is not anonymous.
fn named_var(t: &ast::Term) -> Option<String> {
    match &t.kind {
        ast::TermKind::Var(v) if !v.starts_with('_') => Some(v.clone()),
        _ => None,
    }
}

fn number(t: &ast::Term) -> Option<f64> {
    match t.kind {
        ast::TermKind::Int(i) => Some(i as f64),
        ast::TermKind::Float(x) => Some(x),
        _ => None,
    }
}

/// ProbLog's completion of AD evidence: when all heads of a tunable AD instance but one are
/// observed false and that one is unobserved, it is taken as true (ADs are assumed
/// exhaustive). Applies, as in ProbLog, to propositional heads and to heads of different
/// predicates sharing their arguments.
fn infer_ad_values(tunables: &[Tunable], examples: &[Example]) -> Vec<Example> {
    let mut ads: FxHashMap<u32, Vec<&Tunable>> = FxHashMap::default();
    for t in tunables {
        ads.entry(t.source).or_default().push(t);
    }
    let mut groups: Vec<Vec<&ast::Term>> = ads
        .into_values()
        .filter(|h| h.len() > 1)
        .map(|h| h.iter().map(|t| &t.atom).collect())
        .collect();
    groups.sort_by_key(|g| g[0].span.start);
    if groups.is_empty() {
        return examples.to_vec();
    }
    examples
        .iter()
        .map(|e| model_text::complete_ad_evidence(&groups, tunables, e))
        .collect()
}
