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
//!    tunable clause instance relevant to it (reachable from its evidence) the roots
//!    `body ∧ E_x` and `head_i ∧ body ∧ E_x`.
//! 3. **EM.** The roots are flattened into one circuit ([`Flat`]); every iteration evaluates
//!    all of them in one sweep with the current parameters (the log-probability semiring), giving `P(body | e)` and
//!    `P(head_i ∧ body | e)` per instance; a parameter becomes Σ counts(head ∧ body) / Σ
//!    counts(body) (kept when no example makes its body possible), ADs are normalised
//!    (`--normalize`, the default), and iteration stops as ProbLog's does: after `-n` rounds, or
//!    when the sum of the log-parameters improves by less than `-d`.
//!
//! The counts follow ProbLog's estimator exactly, including its treatment of AD heads: a head
//! counts only when its arguments are among those of the heads the example reaches, and the
//! rule's body counts once per such head (so without normalisation a propositional AD's
//! weights come out divided by its number of heads, as in ProbLog). The one difference: the
//! reported score is the true log-likelihood `Σ log P(e)` (ProbLog's is altered by its
//! evidence propagation).

pub mod examples;
pub mod model_text;

use crate::circuit::bdd::{Bdd, BddRef, FALSE, TRUE};
use crate::circuit::{self, CompileOptions};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate::flat::{self, Flat};
use crate::evaluate::semiring::LogProbability;
use crate::ground::ground_program::{self, GroundProgram, GroupKind, Lit, NodeId, NodeKind};
use crate::ground::{self, GroundOptions};
use crate::session::Session;
use crate::syntax::ast;
use crate::term::Term;
use examples::Example;
pub use model_text::Parameter;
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
    /// This head's own `t(_, X, ...)` arguments after the first, which name a keyed
    /// parameter position by position (`t(_,1)::c(1)`).
    pub name_vars: Vec<Option<String>>,
    /// The clause's variables, in the order of a ground instance's variable list.
    pub clause_vars: Vec<String>,
    pub start: f64,
    /// The mass the clause's tunable heads share: 1 minus its fixed heads' probabilities.
    pub available: f64,
    /// Span of the whole clause and of the annotation, for the learned program's text.
    pub clause_span: crate::source::Span,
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
    /// Distinct examples, and examples ignored because their evidence is impossible.
    pub distinct_examples: usize,
    pub ignored_examples: usize,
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

/// Learns the parameters of the session's program from the examples.
pub fn learn(
    session: &Session,
    model_file: crate::source::FileId,
    examples: &[Example],
    options: &LfiOptions,
) -> Result<Learned, Vec<Diagnostic>> {
    let tunables = tunables(session, model_file, options.seed)?;
    let examples = infer_ad_values(&tunables, examples);
    let distinct = distinct_examples(examples);
    let (atoms, atom_index) = observed_atoms(&distinct);
    let queries: String = atoms.iter().map(|a| format!("query({a}).\n")).collect();
    let mut grounded = session.with_facts("<examples>", &queries)?;
    let ground_options = GroundOptions {
        record_calls: true,
        ..options.ground.clone()
    };
    let (mut gp, _) = ground::ground(
        &grounded.program,
        grounded.builtins(),
        &ground_options,
        None,
    )?;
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
    let instances = instances(&gp, &tunables)?;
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
    let mut ignored = 0;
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
        let probs = head_probabilities(&instances, &keys, &params);
        let weights = level_weights(&circuit.vars, &level_of, &instances, &probs);
        let values = log_values(&flat, &weights);
        let (counts, ll, skipped) = expected_counts(&plans, &values, &instances, &keys, &probs);
        log_likelihood = ll;
        ignored = skipped;
        let score = params.update(&counts);
        if options.normalize {
            params.normalize(&tunables);
        }
        delta = score - previous;
        previous = score;
    }
    let key_terms = keys.iter().zip(instances.iter().map(|i| i.key.as_slice()));
    let mut values = model_text::parameters(params.values, key_terms);
    // A keyed parameter no example reaches keeps its start, under its unkeyed name (ProbLog).
    for (vals, t) in values.iter_mut().zip(&tunables) {
        if vals.is_empty() {
            vals.push(Parameter {
                key: Vec::new(),
                value: t.start,
            });
        }
    }
    Ok(Learned {
        tunables,
        values,
        log_likelihood,
        iterations,
        distinct_examples: distinct.len(),
        ignored_examples: ignored,
    })
}

/// Makes the atoms that hold a tunable choice no target reaches targets too, so the circuit
/// has their variables: a choice met only on a failed branch (`path(a,a)` tried `edge(a,b)`)
/// still counts for the example that met it, with `P(head | e)` its prior.
fn add_unused_tunables(gp: &mut GroundProgram) {
    let relevant = gp.relevant_nodes();
    let mut is_relevant = vec![false; gp.nodes.len()];
    for n in relevant {
        is_relevant[n.0 as usize] = true;
    }
    let tunable_choice = |gp: &GroundProgram, l: &Lit| {
        !l.is_neg()
            && !is_relevant[l.node().0 as usize]
            && matches!(gp.node(l.node()).kind, NodeKind::Choice { group, .. }
                if gp.groups[group as usize].kind == GroupKind::Tunable)
    };
    let owners: Vec<NodeId> = (0..gp.nodes.len() as u32)
        .map(NodeId)
        .filter(|&n| {
            gp.node(n).bodies.iter().any(|&b| {
                gp.bodies[b as usize].iter().any(|l| tunable_choice(gp, l))
            })
        })
        .collect();
    for n in owners {
        let term = gp.node_term(n);
        gp.queries.push(ground_program::Target {
            term,
            lit: Some(Lit::pos(n)),
            span: Default::default(),
        });
    }
}

/// The distinct examples with their multiplicity, in first-seen order.
fn distinct_examples(examples: Vec<Example>) -> Vec<(Example, f64)> {
    let mut distinct: Vec<(Example, f64)> = Vec::new();
    let mut index_of: FxHashMap<Example, usize> = FxHashMap::default();
    for e in examples {
        match index_of.get(&e) {
            Some(&i) => distinct[i].1 += 1.0,
            None => {
                index_of.insert(e.clone(), distinct.len());
                distinct.push((e, 1.0));
            }
        }
    }
    distinct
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
        // ProbLog keys every head of a clause by the variables of its *last* head's
        // annotation (so `t(_,X)::c(X); t(_)::b(X)` has one unkeyed parameter per head).
        let key_vars: Vec<String> = match choices.last().map(|c| &c.annotation) {
            Some(ast::Annotation::Tunable { init, args }) => std::iter::once(init)
                .chain(args)
                .filter_map(named_var)
                .collect(),
            _ => Vec::new(),
        };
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

/// One ground instance of a tunable clause: its parameters and the circuit functions.
struct Instance {
    /// Tunables (indices into the tunable list) of the clause, by head index.
    heads: Vec<Option<usize>>,
    /// Fixed probabilities of the clause's other heads, by head index (NaN for tunables).
    fixed: Vec<f64>,
    key: Vec<Term>,
    /// The body instance's ground-program literals' OR-of-ANDs, and the choice node per head.
    bodies: Vec<Vec<Lit>>,
    members: Vec<(u32, NodeId)>,
    /// The arguments of each head's atom in this instance (canonical text; `None` when a
    /// head has variables the other heads do not bind).
    args: Vec<Option<String>>,
}

/// The tunable clause instances of the ground program.
fn instances(gp: &GroundProgram, tunables: &[Tunable]) -> Result<Vec<Instance>, Vec<Diagnostic>> {
    let mut by_source: FxHashMap<u32, Vec<(u32, usize)>> = FxHashMap::default();
    for (k, t) in tunables.iter().enumerate() {
        by_source.entry(t.source).or_default().push((t.index, k));
    }
    // The bodies each choice node occurs in, without the choice itself.
    let mut bodies_of: FxHashMap<NodeId, Vec<Vec<Lit>>> = FxHashMap::default();
    for n in 0..gp.nodes.len() {
        for &b in &gp.nodes[n].bodies {
            let body = &gp.bodies[b as usize];
            for l in body.iter() {
                if matches!(gp.node(l.node()).kind, NodeKind::Choice { .. }) && !l.is_neg() {
                    let rest: Vec<Lit> = body.iter().copied().filter(|x| x != l).collect();
                    bodies_of.entry(l.node()).or_default().push(rest);
                }
            }
        }
    }
    let mut out = Vec::new();
    for group in &gp.groups {
        if group.kind != GroupKind::Tunable {
            continue;
        }
        let Some(heads_of) = by_source.get(&group.source) else {
            continue;
        };
        let mut heads = vec![None; group.probs.len()];
        for &(index, k) in heads_of {
            if let Some(slot) = heads.get_mut(index as usize) {
                *slot = Some(k);
            }
        }
        let mut members = group.members.clone();
        members.sort();
        // The key, from the first materialised tunable head or else the instance's bindings.
        let tunable_head = members.iter().find_map(|&(index, m)| {
            let k = heads[index as usize]?;
            match gp.node(m).kind {
                NodeKind::Choice { head, .. } => Some((k, gp.key_term(head))),
                _ => None,
            }
        });
        let (t, head) = match tunable_head {
            Some((k, head)) => (&tunables[k], Some(head)),
            None => (&tunables[heads_of[0].1], None),
        };
        let bindings = group.vars.map(|v| gp.key_term(v));
        let key = model_text::key_of(t, head.as_ref(), bindings.as_ref())?;
        let mut bodies: Vec<Vec<Lit>> = members
            .iter()
            .flat_map(|(_, m)| bodies_of.get(m).cloned().unwrap_or_default())
            .collect();
        bodies.sort();
        bodies.dedup();
        let fixed = group
            .probs
            .iter()
            .enumerate()
            .map(|(i, p)| if heads[i].is_some() { f64::NAN } else { *p })
            .collect();
        let patterns: Vec<Option<&ast::Term>> =
            heads.iter().map(|h| h.map(|k| &tunables[k].atom)).collect();
        let known: Vec<(usize, Term)> = members
            .iter()
            .filter_map(|&(index, m)| match gp.node(m).kind {
                NodeKind::Choice { head, .. } => Some((index as usize, gp.key_term(head))),
                _ => None,
            })
            .collect();
        let args = model_text::head_args(&patterns, &known);
        out.push(Instance {
            heads,
            fixed,
            key,
            bodies,
            members,
            args,
        });
    }
    Ok(out)
}

/// Roots of all examples, deduplicated.
#[derive(Default)]
struct RootSet {
    list: Vec<BddRef>,
    slot: FxHashMap<BddRef, usize>,
}

impl RootSet {
    fn add(&mut self, r: BddRef) -> usize {
        *self.slot.entry(r).or_insert_with(|| {
            self.list.push(r);
            self.list.len() - 1
        })
    }
}

/// What to read from the sweep for one example: its evidence root, and per relevant instance
/// the body root and a root per head (`None` for heads not in the circuit: their count
/// follows from the `none` root).
struct ExamplePlan {
    evidence: usize,
    instances: Vec<InstancePlan>,
}

struct InstancePlan {
    instance: usize,
    body: usize,
    heads: Vec<Option<usize>>,
    /// `body ∧ no materialised head ∧ e`, when some heads are not in the circuit.
    none: Option<usize>,
    /// Which heads count their body (ProbLog's queries, see `plan_example`), and how many
    /// times the rule's body is counted.
    counted: Vec<bool>,
    multiplicity: f64,
}

#[allow(clippy::too_many_arguments)]
fn plan_example(
    gp: &GroundProgram,
    bdd: &mut Bdd,
    node_bdd: &[BddRef],
    base_evidence: BddRef,
    example: &Example,
    atom_index: &FxHashMap<String, usize>,
    atom_lits: &[Option<Lit>],
    atom_tables: &[Option<u32>],
    instances: &[Instance],
    roots: &mut RootSet,
) -> Result<ExamplePlan, crate::circuit::bdd::Exhausted> {
    let lit_bdd = |bdd: &mut Bdd, l: Lit| circuit::literal(bdd, node_bdd, l);
    let mut e = base_evidence;
    let (mut start_nodes, mut start_tables) = (Vec::new(), Vec::new());
    for (atom, value) in &example.atoms {
        let i = atom_index[atom];
        let f = match atom_lits[i] {
            Some(l) => {
                match atom_tables[i] {
                    Some(t) => start_tables.push(t),
                    None => start_nodes.push(l.node()),
                }
                lit_bdd(bdd, l)?
            }
            None => {
                start_tables.extend(atom_tables[i]);
                FALSE
            }
        };
        let f = if *value { f } else { bdd.not(f)? };
        e = bdd.and(e, f)?;
    }
    // Instances relevant to the example: the choices its own grounding would touch, as
    // ProbLog grounds each example on its own and keeps every fact it met, on failed
    // branches too (a query without a table: the choices its derivations hold).
    let mut reachable = reachable_choices(gp, &start_nodes);
    if let Some(g) = &gp.call_graph {
        reachable.extend(g.touched(&start_tables));
    }
    let mut plans = Vec::new();
    for (i, inst) in instances.iter().enumerate() {
        // The tunable heads this example's ground program reaches; none: the instance is
        // irrelevant (ProbLog queries only the tunable heads its ground program holds, so a
        // fixed head beside them does not make the instance count).
        let reached: Vec<u32> = inst
            .members
            .iter()
            .filter(|(index, m)| inst.heads[*index as usize].is_some() && reachable.contains(m))
            .map(|&(index, _)| index)
            .collect();
        if reached.is_empty() {
            continue;
        }
        // ProbLog queries every head of the AD with the arguments of each reached head; a
        // query whose arguments are not that head's own names no atom and counts 0. So a head
        // counts its body only if its arguments are among the reached heads', and the body
        // of the rule is counted once per head that does.
        let reached_args: Vec<&Option<String>> =
            reached.iter().map(|&h| &inst.args[h as usize]).collect();
        let counted: Vec<bool> = inst
            .args
            .iter()
            .map(|a| a.is_some() && reached_args.contains(&a))
            .collect();
        let multiplicity = counted.iter().filter(|&&c| c).count().max(1) as f64;
        let mut body = FALSE;
        for b in &inst.bodies {
            let mut conj = TRUE;
            for &l in b {
                let f = lit_bdd(bdd, l)?;
                conj = bdd.and(conj, f)?;
            }
            body = bdd.or(body, conj)?;
        }
        let body_e = bdd.and(body, e)?;
        let mut heads = vec![None; inst.heads.len()];
        let mut any = FALSE;
        for &(index, m) in &inst.members {
            let h = node_bdd[m.0 as usize];
            any = bdd.or(any, h)?;
            let r = bdd.and(h, body_e)?;
            heads[index as usize] = Some(roots.add(r));
        }
        let none = if inst.members.len() < inst.heads.len() {
            let not_any = bdd.not(any)?;
            Some(roots.add(bdd.and(not_any, body_e)?))
        } else {
            None
        };
        plans.push(InstancePlan {
            instance: i,
            body: roots.add(body_e),
            heads,
            none,
            counted,
            multiplicity,
        });
    }
    Ok(ExamplePlan {
        evidence: roots.add(e),
        instances: plans,
    })
}

/// Choice nodes reachable from `start` through bodies: the choices of the example's own
/// ground program.
fn reachable_choices(gp: &GroundProgram, start: &[NodeId]) -> rustc_hash::FxHashSet<NodeId> {
    let mut seen = vec![false; gp.nodes.len()];
    let mut stack: Vec<NodeId> = start.to_vec();
    let mut groups = rustc_hash::FxHashSet::default();
    while let Some(n) = stack.pop() {
        if std::mem::replace(&mut seen[n.0 as usize], true) {
            continue;
        }
        if let NodeKind::Choice { .. } = gp.node(n).kind {
            groups.insert(n);
        }
        for &b in &gp.node(n).bodies {
            stack.extend(gp.bodies[b as usize].iter().map(|l| l.node()));
        }
    }
    groups
}

/// Natural logarithm of every root's weighted count (the flat circuit's roots, in order).
fn log_values(flat: &Flat, weights: &[f64]) -> Vec<f64> {
    let semiring = LogProbability::new(weights);
    let value = flat::sweep(flat, &semiring);
    flat::root_values(flat, &semiring, &value)
}

/// Current parameter values: per tunable, values by key (in order of first appearance).
struct Params {
    values: Vec<Vec<(String, f64)>>,
    starts: Vec<f64>,
}

impl Params {
    fn new(tunables: &[Tunable]) -> Params {
        Params {
            values: tunables
                .iter()
                .map(|t| {
                    if t.key_vars.is_empty() {
                        vec![(String::new(), t.start)]
                    } else {
                        Vec::new()
                    }
                })
                .collect(),
            starts: tunables.iter().map(|t| t.start).collect(),
        }
    }

    fn get(&self, t: usize, key: &str) -> f64 {
        self.values[t]
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| *v)
            .unwrap_or(self.starts[t])
    }

    fn set(&mut self, t: usize, key: &str, v: f64) {
        match self.values[t].iter_mut().find(|(k, _)| k == key) {
            Some(slot) => slot.1 = v,
            None => self.values[t].push((key.to_string(), v)),
        }
    }

    /// The M step; returns ProbLog's convergence score (Σ log of the updated parameters).
    fn update(&mut self, counts: &Counts) -> f64 {
        let mut score = 0.0;
        for ((t, key), (body, par)) in counts {
            let p = if *par <= 1e-15 {
                // No example makes this body possible: the parameter keeps its value.
                self.get(*t, key)
            } else if *body <= 1e-15 {
                0.0
            } else {
                let p = body / par;
                if p > 0.0 {
                    score += p.ln();
                }
                p
            };
            self.set(*t, key, p);
        }
        score
    }

    /// Scales each tunable AD's weights (per key) to the mass its fixed heads leave, as ProbLog's
    /// `_normalize_weights` does.
    fn normalize(&mut self, tunables: &[Tunable]) {
        let mut ads: Vec<(u32, Vec<usize>)> = Vec::new();
        for (k, t) in tunables.iter().enumerate() {
            match ads.iter_mut().find(|(s, _)| *s == t.source) {
                Some((_, v)) => v.push(k),
                None => ads.push((t.source, vec![k])),
            }
        }
        for (_, members) in ads.into_iter().filter(|(_, m)| m.len() > 1) {
            let mut keys: Vec<String> = Vec::new();
            for &m in &members {
                for (k, _) in &self.values[m] {
                    if !keys.contains(k) {
                        keys.push(k.clone());
                    }
                }
            }
            for key in keys {
                let w: f64 = members
                    .iter()
                    .map(|&m| {
                        self.values[m]
                            .iter()
                            .find(|(k, _)| *k == key)
                            .map(|(_, v)| *v)
                            .unwrap_or(0.0)
                    })
                    .sum();
                let available = tunables[members[0]].available;
                let n = if w != 0.0 { available / w } else { available };
                for &m in &members {
                    let v = self.values[m]
                        .iter()
                        .find(|(k, _)| *k == key)
                        .map(|(_, v)| *v)
                        .unwrap_or(0.0);
                    self.set(m, &key, v * n);
                }
            }
        }
    }
}

/// Per instance, the current probability of each head (fixed heads keep theirs).
fn head_probabilities(instances: &[Instance], keys: &[String], params: &Params) -> Vec<Vec<f64>> {
    instances
        .iter()
        .zip(keys)
        .map(|(inst, key)| {
            inst.heads
                .iter()
                .enumerate()
                .map(|(i, h)| match h {
                    Some(t) => params.get(*t, key),
                    None if inst.fixed[i].is_nan() => 0.0,
                    None => inst.fixed[i],
                })
                .collect()
        })
        .collect()
}

/// Circuit weights for the current parameters: each instance's materialised heads become
/// sequentially normalised variables, as the compiler encodes them.
fn level_weights(
    vars: &[crate::circuit::Variable],
    level_of: &FxHashMap<NodeId, usize>,
    instances: &[Instance],
    probs: &[Vec<f64>],
) -> Vec<f64> {
    let mut weights: Vec<f64> = vars.iter().map(|v| v.weight).collect();
    for (inst, p) in instances.iter().zip(probs) {
        let mut remaining = 1.0;
        for &(index, m) in &inst.members {
            let q = p[index as usize];
            let w = if remaining <= 1e-15 {
                0.0
            } else {
                (q / remaining).clamp(0.0, 1.0)
            };
            remaining -= q;
            if let Some(&l) = level_of.get(&m) {
                weights[l] = w;
            }
        }
    }
    weights
}

/// ProbLog 2.3 reads a conditional probability below 1e-6 as 0 when it collects the counts;
/// the estimator keeps that rule so the learned numbers agree.
fn floor(p: f64) -> f64 {
    if p < 1e-6 {
        0.0
    } else {
        p
    }
}

/// Expected counts per parameter: `(tunable, key) → (Σ m·P(head ∧ body | e), Σ m·P(body | e))`.
type Counts = Vec<((usize, String), (f64, f64))>;

/// The E step over all examples, in order of first appearance of each parameter; also the
/// log-likelihood and the number of examples whose evidence is impossible (skipped).
fn expected_counts(
    plans: &[(ExamplePlan, f64)],
    values: &[f64],
    instances: &[Instance],
    keys: &[String],
    probs: &[Vec<f64>],
) -> (Counts, f64, usize) {
    let mut counts: Counts = Vec::new();
    let mut slot: FxHashMap<(usize, String), usize> = FxHashMap::default();
    let (mut log_likelihood, mut ignored) = (0.0, 0);
    for (plan, m) in plans {
        let z = values[plan.evidence];
        if z == f64::NEG_INFINITY {
            ignored += 1;
            continue;
        }
        log_likelihood += m * z;
        for ip in &plan.instances {
            let inst = &instances[ip.instance];
            let p = &probs[ip.instance];
            let key = &keys[ip.instance];
            let par = floor((values[ip.body] - z).exp()) * ip.multiplicity;
            // A head outside the circuit is chosen only when no materialised head is: it takes
            // its share p_j / (1 − Σ p_materialised) of the worlds where none of them is.
            let materialised: f64 = inst.members.iter().map(|&(j, _)| p[j as usize]).sum();
            for (i, h) in inst.heads.iter().enumerate() {
                let Some(t) = h else { continue };
                let body = match (ip.heads[i], ip.none) {
                    _ if !ip.counted[i] => 0.0,
                    (Some(r), _) => floor((values[r] - z).exp()),
                    (None, Some(r)) if materialised < 1.0 - 1e-15 => {
                        floor((values[r] - z).exp() * p[i] / (1.0 - materialised))
                    }
                    _ => 0.0,
                };
                let k = (*t, key.clone());
                let s = *slot.entry(k.clone()).or_insert_with(|| {
                    counts.push((k, (0.0, 0.0)));
                    counts.len() - 1
                });
                counts[s].1 .0 += m * body;
                counts[s].1 .1 += m * par;
            }
        }
    }
    (counts, log_likelihood, ignored)
}
