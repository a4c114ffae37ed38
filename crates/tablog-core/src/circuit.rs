//! Knowledge compilation: [`GroundProgram`] → [`Circuit`], an arithmetic circuit in the form of
//! one shared, reduced ordered BDD whose roots are the evidence conjunction and each query
//! conjoined with it.
//!
//! Steps:
//! 1. variable order ([`order`]): a depth-first walk over the ground program gives each choice a
//!    level when first reached (the heads of one AD instance get consecutive levels), and FORCE
//!    refines it; both orders are compiled at once (see [`compile`]);
//! 2. choices: an AD instance with heads h1..hk becomes Boolean variables b1..bk with
//!    `hj = ¬b1 ∧ … ∧ ¬b(j-1) ∧ bj` and weight `pj / (1 − p1 − … − p(j-1))`: every variable is
//!    normalised (w(b) + w(¬b) = 1), so no exactly-one constraint and no smoothing are needed;
//! 3. atoms ([`atoms`]), one strongly connected component at a time in dependency order: acyclic
//!    atoms are the OR of their bodies' ANDs; a cyclic component gets its least fixpoint (the
//!    immediate-consequence operator's, for all worlds at once) from [`fixpoint`]: Gaussian
//!    elimination when no body joins two members, semi-naive iteration otherwise;
//! 4. roots: E = AND of the evidence literals, and every query's own function `q` (the
//!    evaluator counts `q ∧ E` without building it; a single variable `x` gets `P(x ∧ E)` from
//!    one downward (differential) pass over E for all of them at once).
//!
//! A BDD is a deterministic, decomposable circuit, so evaluation is a single sweep.

mod atoms;
pub mod bdd;
pub mod fixpoint;
pub mod order;
mod portfolio;

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::{GroundProgram, GroupKind, Lit, NodeId, NodeKind};
use atoms::{compile_atoms, false_under_evidence};
use bdd::{AtomNamer, Bdd, BddRef, Exhausted, Limits, ProgressHook, Status, FALSE, TRUE};
use std::fmt::Write;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

#[derive(Clone, Debug)]
pub struct CompileOptions {
    /// Nodes per BDD manager (`--max-nodes`).
    pub max_nodes: usize,
    /// Bytes for all the portfolio's managers together (`--max-memory`).
    pub max_bytes: usize,
    /// When compilation must stop (`--timeout`, counted from the start of the run).
    pub deadline: Option<Instant>,
    /// Raised from outside to stop the whole run (the REPL's Ctrl-C, a caller's Stop button):
    /// grounding, compilation, the strategy search, sampling and learning all check it.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Choice groups whose variables take the first levels, in this order (DTProbLog puts the
    /// decisions first so that maximising over them can happen above all summing; MAP puts
    /// the MAP variables first). Empty: the order is chosen for size alone.
    pub front_groups: Vec<u32>,
    /// Try the variable orders in turn under growing node budgets instead of racing them: a
    /// little slower, but the answers are the same to the last bit on every run (the race
    /// decides which order's float rounding one gets; see [`portfolio::in_turn`]). The
    /// placement experiment needs this to be reproducible.
    pub reproducible: bool,
    /// Called about once a second per portfolio member while it compiles, and when it
    /// finishes (`-v` prints these on stderr).
    pub progress: Option<ProgressHook>,
    /// Compile every atom's BDD into `Circuit::node_bdd`. Off, a cyclic component may leave
    /// members that nothing outside it uses FALSE (they are eliminated without being solved);
    /// `lfi` reads arbitrary body literals and sets it.
    pub every_atom: bool,
    /// Keep only the targets' BDDs (queries, evidence, utilities, constraints) in
    /// `Circuit::node_bdd`: any other atom's BDD is dropped once the last component that uses
    /// it is compiled, so that dead nodes are collected within the portfolio's small node
    /// budgets too (`atoms::compile_atoms`). For runs that only evaluate the targets (`dt`);
    /// whoever reads other atoms afterwards (explain, more evidence in the REPL) leaves it off.
    pub targets_only: bool,
}

impl CompileOptions {
    /// Whether atoms that are no target are dropped after their last user: `targets_only`,
    /// unless `every_atom` asks for every atom's BDD.
    pub(crate) fn drops_inner_atoms(&self) -> bool {
        self.targets_only && !self.every_atom
    }
}

impl Default for CompileOptions {
    fn default() -> Self {
        CompileOptions {
            max_nodes: 60_000_000,
            max_bytes: usize::MAX,
            deadline: None,
            interrupt: None,
            front_groups: Vec::new(),
            reproducible: false,
            progress: None,
            every_atom: false,
            targets_only: false,
        }
    }
}

/// What a circuit variable stands for.
#[derive(Clone, Debug)]
pub struct Variable {
    /// The ground-program choice node.
    pub node: NodeId,
    /// Weight of the variable being true.
    pub weight: f64,
    pub group: u32,
    /// Which head of the group this variable decides.
    pub index: u32,
}

pub struct Circuit<'c> {
    pub bdd: Bdd<'c>,
    /// Variables by level.
    pub vars: Vec<Variable>,
    /// The evidence conjunction.
    pub evidence: BddRef,
    /// One root per query: the query's own function, not conjoined with the evidence (same
    /// order as the ground program's queries); `evaluate` counts `query ∧ evidence` by a paired
    /// descent, or by the downward pass for a single variable (see `query_vars`).
    pub queries: Vec<BddRef>,
    /// `Some((level, positive))` when a query is just a variable or its negation: its marginal
    /// then comes from the downward pass over the evidence, with no per-query conjunction.
    pub query_vars: Vec<Option<(u32, bool)>>,
    /// One root per utility: `literal ∧ evidence` (same order as the ground program's).
    pub utilities: Vec<BddRef>,
    /// One root per strategy constraint: the worlds that violate it, `¬constraint ∧ evidence`
    /// for `ensure_true`, `constraint ∧ evidence` for `ensure_false`.
    pub violations: Vec<BddRef>,
    /// BDD of every compiled ground node (FALSE for nodes not compiled).
    pub node_bdd: Vec<BddRef>,
    /// Number of leading levels taken by `CompileOptions::front_groups`.
    pub front_levels: u32,
    /// Compiled with `CompileOptions::targets_only`: `node_bdd` holds the targets' BDDs only.
    pub targets_only: bool,
}

impl Circuit<'_> {
    pub fn roots(&self) -> Vec<BddRef> {
        std::iter::once(self.evidence)
            .chain(self.queries.iter().copied())
            .chain(self.utilities.iter().copied())
            .chain(self.violations.iter().copied())
            .collect()
    }

    /// The `--dump circuit` printer.
    pub fn dump(&self, gp: &GroundProgram) -> String {
        let mut out = String::new();
        let roots = self.roots();
        let seen = self.bdd.reachable(&roots);
        let _ = writeln!(
            out,
            "% {} variables, {} nodes",
            self.vars.len(),
            self.bdd.size(&roots)
        );
        for (level, v) in self.vars.iter().enumerate() {
            let _ = writeln!(
                out,
                "var {level}: {} (w = {})",
                gp.node_name(v.node),
                v.weight
            );
        }
        for (i, n) in self.bdd.nodes.iter().enumerate().skip(2) {
            if seen[i] {
                let _ = writeln!(out, "n{i} = ite(v{}, n{}, n{})", n.level, n.hi, n.lo);
            }
        }
        let _ = writeln!(out, "evidence = n{}", self.evidence);
        for (q, r) in gp.queries.iter().zip(&self.queries) {
            let _ = writeln!(out, "query {} = n{}", q.term, r);
        }
        out
    }
}

/// The message when every portfolio member ran out: which budget, and how large the ground
/// program and the circuit had grown.
pub(crate) fn budget_error(
    gp: &GroundProgram,
    options: &CompileOptions,
    reason: Exhausted,
    peak_nodes: usize,
    started: Instant,
) -> Vec<Diagnostic> {
    let relevant = gp.relevant_nodes();
    let choices = relevant
        .iter()
        .filter(|&&n| matches!(gp.node(n).kind, NodeKind::Choice { .. }))
        .count();
    let rules: usize = relevant.iter().map(|&n| gp.node(n).bodies.len()).sum();
    let (code, what, help) = match reason {
        Exhausted::Time => (
            "tablog::circuit::time_budget",
            "ran out of time (`--timeout`)".to_string(),
            "raise `--timeout`",
        ),
        Exhausted::Interrupted => (
            "tablog::circuit::interrupted",
            "was interrupted".to_string(),
            "let it run longer",
        ),
        Exhausted::Memory => (
            "tablog::circuit::memory_budget",
            format!(
                "ran out of memory: the circuits reached the {} MiB budget (`--max-memory`)",
                options.max_bytes >> 20
            ),
            "raise `--max-memory`",
        ),
        _ => (
            "tablog::circuit::node_budget",
            format!(
                "exceeds its budget of {} nodes (`--max-nodes`)",
                options.max_nodes
            ),
            "raise `--max-nodes`",
        ),
    };
    let message = format!(
        "compile stage {what} after {:.2} s; ground program: {} atoms and choices ({choices} choices, {rules} rules); circuit: {peak_nodes} BDD nodes when stopped",
        started.elapsed().as_secs_f64(),
        relevant.len()
    );
    vec![Diagnostic::new(ErrorClass::CompilationLimit, code, message)
        .help(format!("{help}, or ask fewer queries or less evidence: the program's width may be too high for exact compilation"))]
}

/// The variable orders the compiler tries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// A walk refined by FORCE ([`order::refined`]): every choice moves to the centre of gravity
    /// of the rules it occurs in, which keeps grids, rings and social networks narrow.
    Force,
    /// Depth-first from the evidence, then the queries: keeps each proof's variables together
    /// (independent parts sharing a hub, as in `coins`).
    Depth,
}

impl Order {
    /// The member's name in progress reports.
    pub fn name(self) -> &'static str {
        match self {
            Order::Force => "force",
            Order::Depth => "depth",
        }
    }
}

/// Arena size (nodes) from which dead nodes are collected between components; after each
/// collection the next one waits until the arena has doubled again.
const COLLECT_FROM: usize = 1 << 20;

/// Arena size (nodes) from which the dead nodes are collected once more after compilation.
const FINAL_COLLECT_FROM: usize = 1 << 17;

/// Compiles the ground program's queries and evidence into one shared BDD.
///
/// Neither order wins on every program, so both are compiled at once on two threads (a
/// portfolio); the first to finish wins and cancels the other. Both give the same function, so
/// the answers do not depend on which one wins (up to float rounding in the last digits).
/// Small programs are probed first on one thread ([`portfolio::probe`]); in the race the
/// FORCE member gets a head start of [`portfolio::HEAD_START`]: most programs are done by then,
/// and a second thread would only compete for the cores (docs/benchmarks.md, "Design
/// measurements"). A member that runs out of nodes or memory starts the next one at once.
pub fn compile(
    gp: &GroundProgram,
    options: &CompileOptions,
) -> Result<Circuit<'static>, Vec<Diagnostic>> {
    let started = Instant::now();
    let mut limits = Limits::new(options.deadline, options.max_bytes);
    limits.progress = options.progress.clone();
    limits.interrupt = options.interrupt.clone();
    let atom_name = |n: u32| gp.node_name(NodeId(n));
    if limits.progress.is_some() {
        limits.atom_name = Some(AtomNamer(&atom_name));
    }
    let limits = &limits;
    let orders: &[Order] = &[Order::Force, Order::Depth];
    let first = if options.reproducible || THREADS.load(Ordering::Relaxed) == 1 {
        Some(portfolio::in_turn(gp, orders, options, limits))
    } else {
        portfolio::probe(gp, orders, options, limits)
    };
    match first {
        Some(Ok(c)) => {
            // Later users (lfi, explain) build on it under the real budget, not the probe's.
            let mut c = detached(c);
            c.bdd.max_nodes = options.max_nodes;
            return Ok(c);
        }
        Some(Err(CompileError::Fatal(d))) => return Err(d),
        Some(Err(CompileError::Budget(r))) => {
            return Err(budget_error(
                gp,
                options,
                r,
                limits.peak_nodes.load(Ordering::Relaxed),
                started,
            ))
        }
        None => {}
    }
    portfolio::race(gp, orders, options, limits, started)
}

/// The most compiler threads at once (`tablog -j N`, `TABLOG_THREADS`); 0: no limit (the
/// portfolio's race uses two).
static THREADS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Limits the compiler to `n` threads at once for the rest of the process; with one, the
/// orders take turns (as with [`CompileOptions::reproducible`]) instead of racing.
pub fn set_threads(n: usize) {
    THREADS.store(n, Ordering::Relaxed);
}

/// How many threads independent work may use at once: the `-j` limit, else the machine's.
pub fn threads() -> usize {
    match THREADS.load(Ordering::Relaxed) {
        0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
        n => n,
    }
}

/// The winning circuit without the shared budgets, which live only for one `compile` call.
fn detached(c: Circuit<'_>) -> Circuit<'static> {
    Circuit {
        bdd: c.bdd.detach(),
        vars: c.vars,
        evidence: c.evidence,
        queries: c.queries,
        query_vars: c.query_vars,
        utilities: c.utilities,
        violations: c.violations,
        node_bdd: c.node_bdd,
        front_levels: c.front_levels,
        targets_only: c.targets_only,
    }
}

pub(crate) enum CompileError {
    Budget(Exhausted),
    Fatal(Vec<Diagnostic>),
}

impl From<Exhausted> for CompileError {
    fn from(e: Exhausted) -> Self {
        CompileError::Budget(e)
    }
}

/// A portfolio member's variable order (computed once per `compile`, however many node
/// budgets the member is tried under).
fn member_order(gp: &GroundProgram, member: Order) -> Vec<NodeId> {
    match member {
        Order::Force => order::refined(gp),
        Order::Depth => order::depth_first(gp),
    }
}

/// Compiles the ground program with one portfolio member's variable order: choices, atoms
/// component by component, then the roots; the dead nodes are collected at the end.
fn compile_with<'c>(
    gp: &GroundProgram,
    member: Order,
    order: &[NodeId],
    options: &CompileOptions,
    limits: &'c Limits,
) -> Result<Circuit<'c>, CompileError> {
    let status = Status::new(member.name());
    let (order, front_levels) = front_first(gp, order.to_vec(), &options.front_groups);
    let mut bdd = Bdd::new(options.max_nodes);
    bdd.limits = Some(limits);
    bdd.status = status;
    let mut node_bdd = vec![FALSE; gp.nodes.len()];
    let mut vars = Vec::new();
    build_choices(gp, &order, &mut bdd, &mut node_bdd, &mut vars)?;
    let pruned = false_under_evidence(gp);
    compile_atoms(gp, options, &pruned, &mut bdd, &mut node_bdd)?;
    let evidence = evidence_root(gp, &pruned, &mut bdd, &node_bdd)?;
    let queries = query_roots(gp, &mut bdd, &node_bdd)?;
    let query_vars = queries.iter().map(|&f| single_variable(&bdd, f)).collect();
    let (utilities, violations) = decision_roots(gp, evidence, &mut bdd, &node_bdd)?;
    bdd.report(true);
    let mut circuit = Circuit {
        bdd,
        vars,
        evidence,
        queries,
        query_vars,
        utilities,
        violations,
        node_bdd,
        front_levels,
        targets_only: options.drops_inner_atoms(),
    };
    // Drop the dead intermediates, so that evaluation sweeps only the circuit (not worth its
    // cost on small arenas).
    if circuit.bdd.nodes.len() >= FINAL_COLLECT_FROM {
        collect_dead(&mut circuit);
    }
    Ok(circuit)
}

/// E: the conjunction of the evidence literals, and of the pruned atoms being false.
fn evidence_root(
    gp: &GroundProgram,
    pruned: &[bool],
    bdd: &mut Bdd<'_>,
    node_bdd: &[BddRef],
) -> Result<BddRef, CompileError> {
    // The pruned atoms are FALSE above; the evidence says they are false exactly when no rule
    // for them fires in the pruned program.
    let mut conjuncts = Vec::new();
    for (i, _) in pruned.iter().enumerate().filter(|(_, &p)| p) {
        for &b in &gp.nodes[i].bodies {
            let fires = conjunction(bdd, node_bdd, &gp.bodies[b as usize])?;
            conjuncts.push(bdd.not(fires)?);
        }
    }
    for (target, value) in &gp.evidence {
        let f = match target.lit {
            Some(l) => literal(bdd, node_bdd, l)?,
            None => FALSE,
        };
        conjuncts.push(if *value { f } else { bdd.not(f)? });
    }
    Ok(conjoin_deepest_first(bdd, conjuncts)?)
}

/// Every query's own function, not conjoined with E: the evaluator counts `q ∧ E` without
/// building it, which keeps the circuit linear where many queries each touch the whole
/// evidence (`coins`).
fn query_roots(
    gp: &GroundProgram,
    bdd: &mut Bdd<'_>,
    node_bdd: &[BddRef],
) -> Result<Vec<BddRef>, CompileError> {
    let mut queries = Vec::with_capacity(gp.queries.len());
    for q in &gp.queries {
        let f = match q.lit {
            Some(l) => literal(bdd, node_bdd, l)?,
            None => FALSE,
        };
        queries.push(f);
    }
    Ok(queries)
}

/// `Some((level, positive))` when `f` is a single variable or its negation.
fn single_variable(bdd: &Bdd<'_>, f: BddRef) -> Option<(u32, bool)> {
    let node = bdd.nodes[f as usize];
    match (node.lo, node.hi) {
        _ if f < 2 => None,
        (FALSE, TRUE) => Some((node.level, true)),
        (TRUE, FALSE) => Some((node.level, false)),
        _ => None,
    }
}

/// The utilities' roots (`literal ∧ E`) and the strategy constraints' violations.
fn decision_roots(
    gp: &GroundProgram,
    evidence: BddRef,
    bdd: &mut Bdd<'_>,
    node_bdd: &[BddRef],
) -> Result<(Vec<BddRef>, Vec<BddRef>), CompileError> {
    let mut utilities = Vec::with_capacity(gp.utilities.len());
    for u in &gp.utilities {
        let f = match u.target.lit {
            Some(l) => literal(bdd, node_bdd, l)?,
            None => FALSE,
        };
        let f = if u.positive { f } else { bdd.not(f)? };
        utilities.push(bdd.and(f, evidence)?);
    }
    let mut violations = Vec::with_capacity(gp.constraints.len());
    for (c, required) in &gp.constraints {
        let f = match c.lit {
            Some(l) => literal(bdd, node_bdd, l)?,
            None => FALSE,
        };
        let bad = if *required { bdd.not(f)? } else { f };
        violations.push(bdd.and(bad, evidence)?);
    }
    Ok((utilities, violations))
}

/// Compacts the arena to the nodes reachable from the circuit's roots and every atom's BDD,
/// renumbering them in place.
fn collect_dead(c: &mut Circuit<'_>) {
    let mut live: Vec<BddRef> = Vec::with_capacity(
        c.node_bdd.len() + 1 + c.queries.len() + c.utilities.len() + c.violations.len(),
    );
    live.extend(
        c.node_bdd
            .iter()
            .chain([&c.evidence])
            .chain(&c.queries)
            .chain(&c.utilities)
            .chain(&c.violations),
    );
    c.bdd.compact(&mut live);
    let mut live = live.into_iter();
    let mut next = |v: &mut BddRef| *v = live.next().expect("one new index per root");
    c.node_bdd.iter_mut().for_each(&mut next);
    next(&mut c.evidence);
    c.queries
        .iter_mut()
        .chain(c.utilities.iter_mut())
        .chain(c.violations.iter_mut())
        .for_each(&mut next);
}

/// The AND of `fs`, those with the deepest variables first. Conjoining `f` into `g` rebuilds
/// the nodes of `g` above `f`'s deepest level; when `g` lies below `f` instead, the descent
/// reaches `g` through `f`'s TRUE leaf and reuses it whole. In program order, `coins_300`'s 900
/// evidence atoms (one per coin and toss, the coins in level order) cost 2.3M dead nodes; in
/// this order, a few per atom.
fn conjoin_deepest_first(bdd: &mut Bdd, mut fs: Vec<BddRef>) -> Result<BddRef, Exhausted> {
    // Deepest level below each node (children have smaller indices: one ascending sweep).
    let mut deepest = vec![0u32; bdd.nodes.len()];
    for (i, n) in bdd.nodes.iter().enumerate().skip(2) {
        deepest[i] = n
            .level
            .max(deepest[n.lo as usize])
            .max(deepest[n.hi as usize]);
    }
    fs.sort_by_key(|&f| std::cmp::Reverse((deepest[f as usize], bdd.level(f) & (u32::MAX >> 1))));
    let mut acc = TRUE;
    for f in fs {
        acc = bdd.and(acc, f)?;
        if acc == FALSE {
            break;
        }
    }
    Ok(acc)
}

/// The BDD of a ground-program literal, given the BDD of every node.
pub fn literal(bdd: &mut Bdd, node_bdd: &[BddRef], l: Lit) -> Result<BddRef, Exhausted> {
    let f = node_bdd[l.node().0 as usize];
    if l.is_neg() {
        bdd.not(f)
    } else {
        Ok(f)
    }
}

/// Moves the members of `front` (in that order) before every other choice node.
fn front_first(gp: &GroundProgram, order: Vec<NodeId>, front: &[u32]) -> (Vec<NodeId>, u32) {
    if front.is_empty() {
        return (order, 0);
    }
    let mut in_front = vec![false; gp.groups.len()];
    let mut out = Vec::with_capacity(order.len());
    let relevant: rustc_hash::FxHashSet<NodeId> = order.iter().copied().collect();
    for &g in front {
        if !std::mem::replace(&mut in_front[g as usize], true) {
            out.extend(
                order::sorted_members(gp, g)
                    .into_iter()
                    .map(|(_, m)| m)
                    .filter(|m| relevant.contains(m)),
            );
        }
    }
    let levels = out.len() as u32;
    out.extend(order.into_iter().filter(|&n| match gp.node(n).kind {
        NodeKind::Choice { group, .. } => !in_front[group as usize],
        _ => true,
    }));
    (out, levels)
}

fn build_choices(
    gp: &GroundProgram,
    order: &[NodeId],
    bdd: &mut Bdd,
    node_bdd: &mut [BddRef],
    vars: &mut Vec<Variable>,
) -> Result<(), Exhausted> {
    // Levels follow `order`; an AD instance's heads are consecutive there.
    let mut level_of = vec![u32::MAX; gp.nodes.len()];
    for (level, &n) in order.iter().enumerate() {
        level_of[n.0 as usize] = level as u32;
        let NodeKind::Choice { group, index, .. } = gp.node(n).kind else {
            unreachable!("only choices are ordered")
        };
        vars.push(Variable {
            node: n,
            weight: 0.0,
            group,
            index,
        });
    }
    let mut done = vec![false; gp.groups.len()];
    for &n in order {
        let NodeKind::Choice { group, .. } = gp.node(n).kind else {
            continue;
        };
        if std::mem::replace(&mut done[group as usize], true) {
            continue;
        }
        let g = &gp.groups[group as usize];
        let members = order::sorted_members(gp, group);
        if g.kind == GroupKind::Decision {
            // Each head of a decision is its own variable; DTProbLog admits only strategies
            // with at most one head of a decision AD chosen (checked on the strategy side).
            // Under that rule head k is equivalent to "k and none before it", and compiling it
            // so keeps the circuit from spelling out worlds where several heads act at once
            // (docs/benchmarks.md, "Design measurements").
            let mut none_before = TRUE;
            for &(_, m) in &members {
                let level = level_of[m.0 as usize];
                vars[level as usize].weight = f64::NAN;
                let v = bdd.var(level)?;
                node_bdd[m.0 as usize] = bdd.and(none_before, v)?;
                let nv = bdd.not(v)?;
                none_before = bdd.and(none_before, nv)?;
            }
            continue;
        }
        let mut none_before = TRUE;
        for (m, w) in head_weights(gp, group) {
            let level = level_of[m.0 as usize];
            vars[level as usize].weight = w;
            let v = bdd.var(level)?;
            node_bdd[m.0 as usize] = bdd.and(none_before, v)?;
            let nv = bdd.not(v)?;
            none_before = bdd.and(none_before, nv)?;
        }
    }
    Ok(())
}

/// The heads of a probabilistic group in level order, each with the weight of its variable
/// `bj` in `hj = ¬b1 ∧ … ∧ ¬b(j-1) ∧ bj`: `pj / (1 − p1 − … − p(j-1))` (NaN for an unset
/// probability, 0 once the heads before took all the mass).
pub(crate) fn head_weights(gp: &GroundProgram, group: u32) -> Vec<(NodeId, f64)> {
    let g = &gp.groups[group as usize];
    let mut remaining = 1.0;
    order::sorted_members(gp, group)
        .into_iter()
        .map(|(index, m)| {
            let p = g.probs.get(index as usize).copied().unwrap_or(f64::NAN);
            let w = if p.is_nan() {
                p
            } else if remaining <= 1e-15 {
                0.0
            } else {
                (p / remaining).clamp(0.0, 1.0)
            };
            if !p.is_nan() {
                remaining -= p;
            }
            (m, w)
        })
        .collect()
}

/// The AND of a body's literals, given the BDD of every node.
fn conjunction(bdd: &mut Bdd, node_bdd: &[BddRef], body: &[Lit]) -> Result<BddRef, CompileError> {
    let mut conj = TRUE;
    for &l in body {
        let f = literal(bdd, node_bdd, l)?;
        conj = bdd.and(conj, f)?;
        if conj == FALSE {
            break;
        }
    }
    Ok(conj)
}
