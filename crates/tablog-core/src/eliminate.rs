//! Exact marginals without a circuit: variable elimination over the factor graph of an
//! acyclic ground program. Ground program → P(query | evidence) of every query, or `None`
//! when the program is outside this method's reach (a cycle, a decision or learnable
//! parameter, a strategy constraint) or too wide for it.
//!
//! The factor graph has a variable per choice group (its outcomes: each head in the ground
//! program, then none) with the group's probabilities as its factor, and a Boolean variable
//! per derived atom defined by 0/1 factors: `a ⇔ ⋁ bodies`, each body `⋀ literals`, broken
//! into chains of binary ANDs and ORs over auxiliary variables so that no factor has more
//! than three variables. An acyclic program's least model is exactly the one assignment
//! these definitions allow in each world, so summing the product of the factors over all
//! variables but a query's gives the query's weight jointly with the evidence (clamped as
//! unary factors).
//!
//! The elimination order comes from a tree decomposition of the interaction graph by the
//! greedy min-fill rule ([`order`]); the cost of a query is then exponential only in the
//! width of that decomposition, not in the number of variables. A grid-shaped Bayesian
//! network, whose ordered BDD is exponential in a whole row of nodes, is eliminated here in
//! tables of about 2^(width + 2) entries.

mod factor;
mod order;

use crate::diagnostics::Diagnostic;
use crate::evaluate::inconsistent_evidence;
use crate::ground::ground_program::{GroundProgram, GroupKind, Lit, NodeId, NodeKind};
use factor::{Factor, VarId};
use rustc_hash::{FxHashMap, FxHashSet};
use std::time::{Duration, Instant};

/// What one run did (for `-v`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Stats {
    /// Variables of the factor graph, and the queries' separate eliminations.
    pub variables: usize,
    pub runs: usize,
    /// Entries of the largest table built, and all multiply-adds.
    pub widest_table: usize,
    pub operations: u64,
}

/// Budgets of an elimination: no table beyond `max_table` entries (the plan is refused
/// before any work), the bytes of all tables alive at once (over the runs on all threads),
/// and the deadline.
#[derive(Clone, Debug)]
pub struct Options {
    pub max_table: usize,
    pub max_bytes: usize,
    pub deadline: Option<Instant>,
    /// The run's interrupt flag (Ctrl-C, a Stop button), looked at before every bucket.
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            max_table: 1 << 24,
            max_bytes: usize::MAX,
            deadline: None,
            interrupt: None,
        }
    }
}

/// Why a program is not answered by elimination.
#[derive(Debug)]
pub enum Refusal {
    /// Outside the method's scope: cycles, decisions, learnable parameters, constraints.
    Scope(&'static str),
    /// The elimination order needs a table of this many entries (log2).
    TooWide(f64),
    /// The deadline passed.
    Time(Duration),
    /// The tables alive at once would pass the memory budget (these bytes).
    Memory(usize),
    /// The interrupt flag was raised.
    Interrupted,
}

/// A literal's test on a factor-graph variable: true iff the variable's value is `value`
/// (`equal`) or any other (`!equal`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
struct Test {
    var: VarId,
    value: u32,
    equal: bool,
}

impl Test {
    fn holds(self, value: u32) -> bool {
        (value == self.value) == self.equal
    }
}

/// A literal of the ground program as the factor graph sees it.
#[derive(Clone, Copy, Debug)]
enum Value {
    Const(bool),
    Test(Test),
}

/// Each query's probability and the run's counts, or the diagnostics of inconsistent evidence.
pub type Marginals = Result<(Vec<f64>, Stats), Vec<Diagnostic>>;

/// Whether `gp` is within the method's scope (acyclic, probabilistic choices only, no
/// strategy constraints), checked without building anything, so that a caller can ask
/// before it tries anything else.
pub fn in_scope(gp: &GroundProgram) -> bool {
    scope(gp, &gp.relevant_nodes()).is_ok()
}

/// [`in_scope`] on the `relevant` nodes of `gp`, with what puts the program outside it.
fn scope(gp: &GroundProgram, relevant: &[NodeId]) -> Result<(), &'static str> {
    if !gp.constraints.is_empty() {
        return Err("strategy constraints");
    }
    let mut uncertain: FxHashSet<NodeId> = FxHashSet::default();
    for &n in relevant {
        match gp.node(n).kind {
            NodeKind::Choice { group, .. } => {
                let g = &gp.groups[group as usize];
                if g.kind != GroupKind::Probabilistic || g.probs.iter().any(|p| !p.is_finite()) {
                    return Err("decisions or learnable parameters");
                }
            }
            _ if !gp.node(n).certain => {
                uncertain.insert(n);
            }
            _ => {}
        }
    }
    if has_cycle(gp, &uncertain) {
        return Err("cycles");
    }
    Ok(())
}

/// A program's factor graph and elimination order, ready to answer its queries.
pub struct Prepared {
    graph: FactorGraph,
    plan: Vec<VarId>,
}

impl Prepared {
    /// The factor graph of `gp` and its elimination order; `Err` when the program is outside
    /// the method's reach or its order needs a table over `options.max_table` entries.
    pub fn new(gp: &GroundProgram, options: &Options) -> Result<Prepared, Refusal> {
        let graph = FactorGraph::build(gp)?;
        let started = Instant::now();
        let stop = || {
            options.deadline.is_some_and(|d| Instant::now() >= d)
                || options
                    .interrupt
                    .as_ref()
                    .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
        };
        let plan =
            order::elimination_order(&graph.domains, &graph.factors, options.max_table, &stop)
                .map_err(|why| match why {
                    order::OrderStop::TooWide(log2) => Refusal::TooWide(log2),
                    _ if options
                        .interrupt
                        .as_ref()
                        .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed)) =>
                    {
                        Refusal::Interrupted
                    }
                    _ => Refusal::Time(started.elapsed()),
                })?;
        Ok(Prepared { graph, plan })
    }

    /// The probability of every query of `gp` (the program it was prepared from) given its
    /// evidence, in `gp.queries` order; the diagnostic of inconsistent evidence, and
    /// `Err(Refusal::Time)` when the deadline passes.
    pub fn marginals(&self, gp: &GroundProgram, options: &Options) -> Result<Marginals, Refusal> {
        let started = Instant::now();
        let graph = &self.graph;
        let mut stats = Stats {
            variables: graph.domains.len(),
            ..Stats::default()
        };
        // Each query's test, and the distinct variables to keep, one elimination each (run
        // on the available threads; each run alone is sequential, so the answers do not
        // depend on the thread count).
        let tests: Vec<Option<Value>> = gp
            .queries
            .iter()
            .map(|q| q.lit.map(|l| graph.value(l)))
            .collect();
        let mut keep: Vec<Option<VarId>> = Vec::new();
        for t in &tests {
            if let Some(Value::Test(t)) = t {
                if !keep.contains(&Some(t.var)) {
                    keep.push(Some(t.var));
                }
            }
        }
        if keep.is_empty() {
            keep.push(None);
        }
        let live = std::sync::atomic::AtomicUsize::new(0);
        let runs = run_all(&keep, |&k| {
            graph.eliminate_except(k, &self.plan, options, started, &live)
        });
        let mut marginal_of: FxHashMap<Option<VarId>, Vec<f64>> = FxHashMap::default();
        for (k, run) in keep.iter().zip(runs) {
            let (marginal, run_stats) = run?;
            stats.runs += 1;
            stats.operations += run_stats.operations;
            stats.widest_table = stats.widest_table.max(run_stats.widest_table);
            marginal_of.insert(*k, marginal);
        }
        let values = tests
            .iter()
            .map(|t| match t {
                None => 0.0,
                Some(Value::Const(v)) => f64::from(u8::from(*v)),
                Some(Value::Test(t)) => {
                    let m = &marginal_of[&Some(t.var)];
                    let hit: f64 = m
                        .iter()
                        .enumerate()
                        .filter(|&(v, _)| t.holds(v as u32))
                        .map(|(_, w)| w)
                        .sum();
                    hit / m.iter().sum::<f64>()
                }
            })
            .collect();
        let total: f64 = marginal_of[&keep[0]].iter().sum();
        if total.is_nan() || total <= 0.0 || graph.impossible {
            return Ok(Err(vec![inconsistent_evidence(gp)]));
        }
        Ok(Ok((values, stats)))
    }
}

/// [`Prepared::new`] and [`Prepared::marginals`] in one.
pub fn marginals(gp: &GroundProgram, options: &Options) -> Result<Marginals, Refusal> {
    Prepared::new(gp, options)?.marginals(gp, options)
}

/// The factors of a ground program (see the module header).
struct FactorGraph {
    /// Each variable's number of values.
    domains: Vec<u32>,
    factors: Vec<Factor>,
    /// The variable of each uncertain derived atom.
    atom_var: FxHashMap<NodeId, VarId>,
    /// Choice node → (its group's variable, its outcome).
    choice_value: FxHashMap<NodeId, (VarId, u32)>,
    /// The evidence contradicts itself outright (an impossible atom observed true).
    impossible: bool,
}

impl FactorGraph {
    fn build(gp: &GroundProgram) -> Result<FactorGraph, Refusal> {
        let relevant = gp.relevant_nodes();
        scope(gp, &relevant).map_err(Refusal::Scope)?;
        let mut graph = FactorGraph {
            domains: Vec::new(),
            factors: Vec::new(),
            atom_var: FxHashMap::default(),
            choice_value: FxHashMap::default(),
            impossible: false,
        };
        // Variables first: groups and uncertain derived atoms.
        let mut group_var: FxHashMap<u32, VarId> = FxHashMap::default();
        for n in relevant {
            match gp.node(n).kind {
                NodeKind::Choice { group, index, .. } => {
                    let g = &gp.groups[group as usize];
                    let var = match group_var.get(&group) {
                        Some(&v) => v,
                        None => {
                            let v = graph.new_var(g.members.len() as u32 + 1);
                            group_var.insert(group, v);
                            let table = g.outcomes().map(|o| g.outcome_probability(o)).collect();
                            graph
                                .factors
                                .push(Factor::new(vec![v], &graph.domains, table));
                            v
                        }
                    };
                    let position = g
                        .members
                        .iter()
                        .position(|&(i, _)| i == index)
                        .expect("a member of its group") as u32;
                    graph.choice_value.insert(n, (var, position));
                }
                NodeKind::Atom(_) | NodeKind::Aux if !gp.node(n).certain => {
                    let v = graph.new_var(2);
                    graph.atom_var.insert(n, v);
                }
                _ => {}
            }
        }
        // Definitions: a ⇔ ⋁ bodies.
        let mut atoms: Vec<(NodeId, VarId)> =
            graph.atom_var.iter().map(|(&n, &v)| (n, v)).collect();
        atoms.sort_unstable();
        for (n, var) in atoms {
            let own = Test {
                var,
                value: 1,
                equal: true,
            };
            let bodies: Vec<Vec<Value>> = gp
                .node(n)
                .bodies
                .iter()
                .map(|&b| {
                    gp.bodies[b as usize]
                        .iter()
                        .map(|&l| graph.value(l))
                        .collect()
                })
                .collect();
            if graph.define_whole(own, &bodies) {
                continue;
            }
            let mut terms: Vec<Value> = Vec::new();
            for literals in &bodies {
                if let Some(t) = graph.chain(literals, Op::And) {
                    terms.push(t);
                }
            }
            match graph.chain(&terms, Op::Or) {
                None | Some(Value::Const(false)) => graph.clamp(own, false),
                Some(Value::Const(true)) => graph.clamp(own, true),
                Some(Value::Test(t)) => graph.definition(own, vec![vec![t]]),
            }
        }
        for (t, observed) in &gp.evidence {
            match t.lit.map(|l| graph.value(l)) {
                None => graph.impossible |= *observed,
                Some(Value::Const(v)) => graph.impossible |= v != *observed,
                Some(Value::Test(test)) => graph.clamp(test, *observed),
            }
        }
        Ok(graph)
    }

    fn new_var(&mut self, domain: u32) -> VarId {
        self.domains.push(domain);
        VarId(self.domains.len() as u32 - 1)
    }

    /// A literal's value: constant for certain and absent atoms, a test otherwise.
    fn value(&self, l: Lit) -> Value {
        let n = l.node();
        let value = if let Some(&(var, value)) = self.choice_value.get(&n) {
            Value::Test(Test {
                var,
                value,
                equal: true,
            })
        } else if let Some(&var) = self.atom_var.get(&n) {
            Value::Test(Test {
                var,
                value: 1,
                equal: true,
            })
        } else {
            // Irrelevant to every target only if certain: a relevant uncertain node has a var.
            Value::Const(true)
        };
        match (value, l.is_neg()) {
            (Value::Const(v), neg) => Value::Const(v != neg),
            (Value::Test(t), true) => Value::Test(Test {
                equal: !t.equal,
                ..t
            }),
            (v, false) => v,
        }
    }

    /// The AND or OR of `items` as one value: constants folded, binary steps defined by new
    /// auxiliary variables; `None` for an empty OR (and an AND with a false item).
    fn chain(&mut self, items: &[Value], op: Op) -> Option<Value> {
        let absorbing = op == Op::Or;
        let mut tests: Vec<Test> = Vec::new();
        for &v in items {
            match v {
                Value::Const(c) if c == absorbing => return Some(Value::Const(absorbing)),
                Value::Const(_) => {}
                Value::Test(t) => {
                    if !tests.contains(&t) {
                        tests.push(t);
                    }
                }
            }
        }
        if tests.is_empty() {
            return match op {
                Op::And => Some(Value::Const(true)),
                Op::Or => None,
            };
        }
        let mut acc = tests[0];
        for &t in &tests[1..] {
            let aux = self.new_var(2);
            let out = Test {
                var: aux,
                value: 1,
                equal: true,
            };
            self.definition(
                out,
                match op {
                    Op::And => vec![vec![acc, t]],
                    Op::Or => vec![vec![acc], vec![t]],
                },
            );
            acc = out;
        }
        Some(Value::Test(acc))
    }

    /// The one 0/1 factor `out ⇔ ⋁ᵢ ⋀ bodies[i]` when its table is small (at most
    /// [`WHOLE_DEFINITION`] entries): a Bayesian network's node and its parents, with the
    /// choices of its rules, then eliminate to its conditional table. `false` (nothing
    /// added) for a larger one, which goes through chains of binary steps instead.
    fn define_whole(&mut self, out: Test, bodies: &[Vec<Value>]) -> bool {
        let mut live: Vec<Vec<Test>> = Vec::new();
        'bodies: for body in bodies {
            let mut tests = Vec::new();
            for v in body {
                match *v {
                    Value::Const(false) => continue 'bodies,
                    Value::Const(true) => {}
                    Value::Test(t) => tests.push(t),
                }
            }
            live.push(tests);
        }
        let scope = definition_scope(out, &live);
        let entries: usize = scope
            .iter()
            .map(|v| self.domains[v.0 as usize] as usize)
            .try_fold(1usize, |acc, d| acc.checked_mul(d))
            .unwrap_or(usize::MAX);
        if entries > WHOLE_DEFINITION {
            return false;
        }
        self.definition(out, live);
        true
    }

    /// The 0/1 factor `out ⇔ ⋁ᵢ ⋀ bodies[i]` over the variables of its tests.
    fn definition(&mut self, out: Test, bodies: Vec<Vec<Test>>) {
        let scope = definition_scope(out, &bodies);
        let factor = Factor::indicator(scope, &self.domains, |value_of| {
            let derived = bodies
                .iter()
                .any(|body| body.iter().all(|t| t.holds(value_of(t.var))));
            out.holds(value_of(out.var)) == derived
        });
        self.factors.push(factor);
    }

    /// The unary factor `test == observed`.
    fn clamp(&mut self, test: Test, observed: bool) {
        let factor = Factor::indicator(vec![test.var], &self.domains, |value_of| {
            test.holds(value_of(test.var)) == observed
        });
        self.factors.push(factor);
    }

    /// Sums the product of all factors over every variable but `keep` (all of them for
    /// `None`), in the plan's order; the unnormalised marginal of `keep` (one entry for none).
    fn eliminate_except(
        &self,
        keep: Option<VarId>,
        plan: &[VarId],
        options: &Options,
        started: Instant,
        live: &std::sync::atomic::AtomicUsize,
    ) -> Result<(Vec<f64>, Stats), Refusal> {
        use std::sync::atomic::Ordering::Relaxed;
        let mut stats = Stats::default();
        // The bytes of this run's tables, also counted in `live` (every run's), given back
        // when the run ends however it ends.
        struct Held<'a>(&'a std::sync::atomic::AtomicUsize, usize);
        impl Drop for Held<'_> {
            fn drop(&mut self) {
                self.0.fetch_sub(self.1, Relaxed);
            }
        }
        let bytes = |f: &Factor| f.table.len() * std::mem::size_of::<f64>();
        let mut held = Held(live, 0);
        let order: Vec<VarId> = plan.iter().copied().filter(|&v| Some(v) != keep).collect();
        let mut rank = vec![usize::MAX; self.domains.len()];
        for (r, v) in order.iter().enumerate() {
            rank[v.0 as usize] = r;
        }
        // Buckets: each factor waits at its first variable to be eliminated.
        let mut buckets: Vec<Vec<Factor>> = vec![Vec::new(); order.len()];
        let mut rest: Vec<Factor> = Vec::new();
        let place = |f: Factor, buckets: &mut Vec<Vec<Factor>>, rest: &mut Vec<Factor>| match f
            .scope
            .iter()
            .map(|v| rank[v.0 as usize])
            .filter(|&r| r != usize::MAX)
            .min()
        {
            Some(r) => buckets[r].push(f),
            None => rest.push(f),
        };
        for f in &self.factors {
            held.1 += bytes(f);
            place(f.clone(), &mut buckets, &mut rest);
        }
        live.fetch_add(held.1, Relaxed);
        for (r, &v) in order.iter().enumerate() {
            if options.deadline.is_some_and(|d| Instant::now() >= d) {
                return Err(Refusal::Time(started.elapsed()));
            }
            if options.interrupt.as_ref().is_some_and(|f| f.load(Relaxed)) {
                return Err(Refusal::Interrupted);
            }
            let bucket = std::mem::take(&mut buckets[r]);
            if bucket.is_empty() {
                continue;
            }
            let size = Factor::sum_out_size(&bucket, v, &self.domains) * std::mem::size_of::<f64>();
            let total = live.fetch_add(size, Relaxed) + size;
            held.1 += size;
            if total > options.max_bytes {
                return Err(Refusal::Memory(total));
            }
            let (mut product, ops) = Factor::sum_out(&bucket, v, &self.domains);
            let freed: usize = bucket.iter().map(bytes).sum();
            live.fetch_sub(freed, Relaxed);
            held.1 -= freed;
            stats.operations += ops;
            stats.widest_table = stats.widest_table.max(product.table.len());
            product.normalise();
            place(product, &mut buckets, &mut rest);
        }
        // What is left is over `keep` alone (or nothing).
        let domain = keep.map_or(1, |v| self.domains[v.0 as usize] as usize);
        let mut marginal = vec![1.0; domain];
        for f in &rest {
            for (value, m) in marginal.iter_mut().enumerate() {
                *m *= match f.scope.as_slice() {
                    [] => f.table[0],
                    [_] => f.table[value],
                    _ => unreachable!("a factor left with more than the kept variable"),
                };
            }
        }
        // Only ratios matter: the largest entry becomes 1.
        let top = marginal.iter().copied().fold(0.0, f64::max);
        if top > 0.0 && top.is_finite() {
            for m in &mut marginal {
                *m /= top;
            }
        }
        Ok((marginal, stats))
    }
}

/// The variables of a definition `out ⇔ ⋁ ⋀ bodies`, sorted.
fn definition_scope(out: Test, bodies: &[Vec<Test>]) -> Vec<VarId> {
    let mut scope: Vec<VarId> = std::iter::once(out.var)
        .chain(bodies.iter().flatten().map(|t| t.var))
        .collect();
    scope.sort_unstable();
    scope.dedup();
    scope
}

/// The most entries of an atom's definition as one factor (see [`FactorGraph::define_whole`]).
const WHOLE_DEFINITION: usize = 1 << 12;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Op {
    And,
    Or,
}

/// `run` of every item, on up to [`crate::circuit::threads`] threads, in the items' order.
fn run_all<T: Sync, R: Send>(items: &[T], run: impl Fn(&T) -> R + Sync) -> Vec<R> {
    let threads = crate::circuit::threads().clamp(1, items.len().max(1));
    if threads == 1 {
        return items.iter().map(run).collect();
    }
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut done: Vec<(usize, R)> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(item) = items.get(i) else {
                            return out;
                        };
                        out.push((i, run(item)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| w.join().expect("an elimination run panicked"))
            .collect()
    });
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, r)| r).collect()
}

/// Whether the `uncertain` derived atoms depend on themselves (through one another: a
/// certain atom is a constant to them).
fn has_cycle(gp: &GroundProgram, uncertain: &FxHashSet<NodeId>) -> bool {
    // Iterative DFS: 0 unvisited, 1 on the path, 2 done.
    let mut state: FxHashMap<NodeId, u8> = FxHashMap::default();
    let successors = |n: NodeId| -> Vec<NodeId> {
        gp.node(n)
            .bodies
            .iter()
            .flat_map(|&b| gp.bodies[b as usize].iter().map(|l| l.node()))
            .filter(|m| uncertain.contains(m))
            .collect()
    };
    let mut roots: Vec<NodeId> = uncertain.iter().copied().collect();
    roots.sort_unstable();
    for root in roots {
        if state.contains_key(&root) {
            continue;
        }
        let mut stack = vec![(root, successors(root), 0usize)];
        state.insert(root, 1);
        while let Some((n, succ, i)) = stack.last_mut() {
            if let Some(&m) = succ.get(*i) {
                *i += 1;
                match state.get(&m) {
                    Some(1) => return true,
                    Some(_) => {}
                    None => {
                        state.insert(m, 1);
                        let s = successors(m);
                        stack.push((m, s, 0));
                    }
                }
            } else {
                state.insert(*n, 2);
                stack.pop();
            }
        }
    }
    false
}
