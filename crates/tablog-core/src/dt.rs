//! DTProbLog: ground program with decisions and utilities + its [`Circuit`] → the strategy of
//! maximum expected utility (MEU).
//!
//! A strategy σ sets every ground decision to 0 or 1; its expected utility is
//! `EU(σ) = Σ_u r_u · P(u ∧ e | σ) / P(e | σ)`. It is admissible when every decision AD has
//! exactly one head chosen, no `ensure_false` (and no failing `ensure_true`) has a positive
//! probability under σ and the evidence, and `P(e | σ) > 0` (ProbLog 2.3 stops with an error there instead).
//!
//! The exact solver ([`solve_exact`], method in [`search`]) never enumerates strategies
//! blindly: it splits the decisions into independent components, then runs a branch and bound
//! per component that re-evaluates only the circuit band above each decision it fixes and skips
//! every subtree whose bounds (max/min evaluation of the circuit over the free decisions) cannot
//! beat the incumbent. Local search ([`solve_local`]) improves single flips from ProbLog's
//! start strategy and also seeds the exact search.

pub mod search;

use crate::circuit::bdd::BddRef;
use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate;
use crate::evaluate::flat::Flat;
use crate::evaluate::semiring::Probability;
use crate::ground::ground_program::{GroundProgram, GroupKind, NodeKind};
use crate::term::{Literal, Term};
use rustc_hash::FxHashMap;
use search::Component;

/// One ground decision: the atom it makes true, its circuit level, its choice group and head.
#[derive(Clone, Debug)]
pub struct Decision {
    pub term: Term,
    pub level: u32,
    pub group: u32,
    pub index: u32,
}

/// The answer of a DTProbLog run.
#[derive(Clone, Debug)]
pub struct Strategy {
    /// Every ground decision and its value, sorted by name (see [`sorted_choices`]).
    pub choices: Vec<Literal>,
    pub score: f64,
    /// False for local search (a local optimum), and for an exact search the time budget cut.
    pub exact: bool,
    /// When the time budget cut the exact search: an upper bound on the optimal expected
    /// utility (`score` is the best found, the optimum lies between the two).
    pub upper_bound: Option<f64>,
    /// Complete strategies evaluated (local search steps, or search leaves).
    pub evaluated: usize,
    /// Independent components the decisions split into (exact solver).
    pub components: usize,
    /// Nodes of the compiled circuit (set by the session).
    pub circuit_nodes: usize,
}

/// The circuit's decision variables in ProbLog's order: the order in which grounding met them,
/// the utilities first (in the order of their clauses), then the evidence, which is the order
/// of the decision atoms in `problog dt`'s ground program. Its local search flips in this
/// order, and among equal strategies its enumeration keeps the first, the smallest in it.
pub fn decisions(gp: &GroundProgram, circuit: &Circuit) -> Vec<Decision> {
    let mut out: Vec<Decision> = circuit
        .vars
        .iter()
        .enumerate()
        .filter(|(_, v)| gp.groups[v.group as usize].kind == GroupKind::Decision)
        .map(|(level, v)| {
            let term = match gp.node(v.node).kind {
                NodeKind::Choice { head, .. } => gp.key_term(head),
                _ => gp.node_term(v.node),
            };
            Decision {
                term,
                level: level as u32,
                group: v.group,
                index: v.index,
            }
        })
        .collect();
    // Grounding order: each choice node is created when grounding first meets it.
    out.sort_by_key(|d| circuit.vars[d.level as usize].node);
    out
}

/// A decision AD with two or more heads in the circuit: at most one of `levels` is chosen,
/// and exactly one when every head of the AD is in the circuit (a head that is not is
/// irrelevant, and choosing it means choosing none of these).
#[derive(Clone, Debug)]
pub struct Exclusive {
    pub levels: Vec<u32>,
    pub exactly: bool,
}

impl Exclusive {
    /// Whether `count` chosen heads satisfy the group.
    fn admits(&self, count: usize) -> bool {
        count <= 1 && (count == 1 || !self.exactly)
    }
}

fn exclusive_groups(gp: &GroundProgram, decisions: &[Decision]) -> Vec<Exclusive> {
    let mut by_group: FxHashMap<u32, Vec<u32>> = FxHashMap::default();
    for d in decisions {
        by_group.entry(d.group).or_default().push(d.level);
    }
    let mut groups: Vec<Exclusive> = by_group
        .into_iter()
        .filter(|(_, l)| l.len() > 1)
        .map(|(g, mut levels)| {
            levels.sort_unstable();
            let exactly = levels.len() == gp.groups[g as usize].probs.len();
            Exclusive { levels, exactly }
        })
        .collect();
    groups.sort_by(|a, b| a.levels.cmp(&b.levels));
    groups
}

fn weights(circuit: &Circuit) -> Vec<f64> {
    circuit.vars.iter().map(|v| v.weight).collect()
}

/// The exact MEU strategy (see [`search`]).
pub fn solve_exact(
    gp: &GroundProgram,
    circuit: &Circuit,
    limits: &SearchLimits,
) -> Result<Strategy, Vec<Diagnostic>> {
    solve(gp, circuit, true, limits)
}

/// When the strategy search must stop: the run's deadline (`--timeout`) and its interrupt flag
/// (Ctrl-C), checked every 1024 nodes of the branch and bound.
#[derive(Clone, Copy, Default)]
pub struct SearchLimits<'a> {
    pub deadline: Option<std::time::Instant>,
    pub interrupt: Option<&'a std::sync::atomic::AtomicBool>,
    /// Stop after this many search nodes (tests look at a search cut part way).
    pub max_visits: Option<u64>,
}

impl SearchLimits<'_> {
    /// The limits of a run's compile options: its deadline and its interrupt flag.
    pub fn of(options: &crate::circuit::CompileOptions) -> SearchLimits<'_> {
        SearchLimits {
            deadline: options.deadline,
            interrupt: options.interrupt.as_deref(),
            max_visits: None,
        }
    }

    /// Whether the run's interrupt flag is up (Ctrl-C, a caller's Stop).
    pub fn interrupted(&self) -> bool {
        self.interrupt
            .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
    }

    fn expired(&self) -> bool {
        self.deadline.is_some_and(|d| std::time::Instant::now() > d)
            || self
                .interrupt
                .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
    }
}

/// Greedy single-flip local search, started (as ProbLog does) from "every decision with a
/// positive utility of its own is taken". Choosing a head of a decision AD clears the others,
/// so the exactly-one constraint can be kept while moving. Stops at a local optimum.
pub fn solve_local(gp: &GroundProgram, circuit: &Circuit) -> Result<Strategy, Vec<Diagnostic>> {
    solve(gp, circuit, false, &SearchLimits::default()).map_err(|mut d| {
        d[0].message = "local search found no admissible strategy: from its start, no single change satisfies the evidence and the constraints".into();
        d[0].help = Some("the exact search (`-s exhaustive`) considers every strategy".into());
        d
    })
}

fn solve(
    gp: &GroundProgram,
    circuit: &Circuit,
    exact: bool,
    limits: &SearchLimits,
) -> Result<Strategy, Vec<Diagnostic>> {
    evaluate::check_weights(gp, circuit, true)?;
    let decisions = decisions(gp, circuit);
    // ProbLog's start strategy: the decisions with a positive utility of their own.
    let start: Vec<bool> = decisions
        .iter()
        .map(|d| {
            gp.utilities
                .iter()
                .any(|u| u.positive && u.reward > 0.0 && u.target.term == d.term)
        })
        .collect();
    let mut evaluated = 0;
    let exclusive = exclusive_groups(gp, &decisions);
    let Partition {
        components,
        constant,
        fixed_violations,
        coupled,
    } = partition(gp, circuit, &decisions, &exclusive);
    let w = weights(circuit);
    let mut roots = vec![circuit.evidence];
    roots.extend(constant.iter().map(|&(r, _)| r));
    roots.extend(&fixed_violations);
    // With coupled evidence there are no constant roots, and the components check P(e | σ).
    let values = if coupled {
        vec![1.0]
    } else {
        evaluate::evaluate_roots(circuit, &Probability { weights: &w }, &roots)
    };
    if values[0] <= 0.0 || values[1 + constant.len()..].iter().any(|&v| v > 0.0) {
        return Err(vec![no_strategy(gp)]);
    }
    let mut score: f64 = constant
        .iter()
        .zip(&values[1..])
        .map(|(&(_, r), &p)| r * p / values[0])
        .sum();
    let mut upper = score;
    let mut cut = false;
    let mut assignment = vec![false; circuit.vars.len()];
    let count = components.len();
    for mut c in components {
        c.decisions
            .sort_by_key(|&d| std::cmp::Reverse(decisions[d].level));
        let seed: Vec<bool> = c.decisions.iter().map(|&d| start[d]).collect();
        let best = search::optimise(circuit, &decisions, &exclusive, &c, seed, exact, limits);
        // Cut by the time budget with a strategy in hand: keep it and the bound. Ctrl-C (or a
        // cut before any strategy was found) stops the run.
        if !best.complete && (limits.interrupted() || best.score == f64::NEG_INFINITY) {
            return Err(vec![search_stopped(limits, c.decisions.len(), best.score)]);
        }
        if best.score == f64::NEG_INFINITY {
            return Err(vec![no_strategy(gp)]);
        }
        cut |= !best.complete;
        upper += best.upper;
        score += best.score;
        evaluated += best.leaves;
        for (&d, &v) in c.decisions.iter().zip(&best.values) {
            assignment[decisions[d].level as usize] = v;
        }
    }
    Ok(Strategy {
        choices: named(&decisions, &assignment),
        // A sum of no terms, or of -0.0 ones, is -0.0 in Rust; ProbLog's starts from 0.0.
        score: score + 0.0,
        exact: exact && !cut,
        upper_bound: cut.then_some(upper + 0.0),
        evaluated,
        components: count,
        circuit_nodes: 0,
    })
}

/// The error for an exact search its limits stopped: which limit, and the best score of the
/// component found so far.
fn search_stopped(limits: &SearchLimits, decisions: usize, best: f64) -> Diagnostic {
    let interrupted = limits
        .interrupt
        .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed));
    let (code, why) = if interrupted {
        ("tablog::dt::interrupted", "interrupted".to_string())
    } else {
        (
            "tablog::dt::time_budget",
            "ran out of time (`--timeout`)".to_string(),
        )
    };
    let found = if best > f64::NEG_INFINITY {
        format!("; the best strategy found so far for this part scores {best} (not proven optimal)")
    } else {
        String::new()
    };
    Diagnostic::new(
        crate::diagnostics::ErrorClass::CompilationLimit,
        code,
        format!("the exact strategy search {why} on a part with {decisions} linked decisions{found}"),
    )
    .help("`-s local` (ProbLog's local search) is fast but may stop at a local optimum; or raise `--timeout`")
}

/// The search problem split into independent parts: the components of linked decisions with
/// their roots, and the roots that depend on no decision.
struct Partition {
    components: Vec<Component>,
    /// Utilities (root, reward) that depend on no decision.
    constant: Vec<(BddRef, f64)>,
    /// Constraint violations that depend on no decision.
    fixed_violations: Vec<BddRef>,
    /// The evidence depends on decisions, so every root is in one component.
    coupled: bool,
}

/// Links decisions that share a utility, a constraint or a decision AD (union-find; evidence
/// that depends on decisions couples every utility through the normalisation), and gives each
/// component its roots.
fn partition(
    gp: &GroundProgram,
    circuit: &Circuit,
    decisions: &[Decision],
    exclusive: &[Exclusive],
) -> Partition {
    let supports = Supports::new(circuit, decisions);
    let evidence_support = supports.of(circuit.evidence);
    // Union-find over decisions: a utility, a constraint or a decision AD links its decisions;
    // evidence that depends on decisions couples every utility through the normalisation.
    let mut parent: Vec<usize> = (0..decisions.len()).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    let link = |ds: &[usize], parent: &mut Vec<usize>| {
        for w in ds.windows(2) {
            let (a, b) = (find(parent, w[0]), find(parent, w[1]));
            parent[a.max(b)] = a.min(b);
        }
    };
    let utility_supports: Vec<Vec<usize>> =
        circuit.utilities.iter().map(|&r| supports.of(r)).collect();
    let violation_supports: Vec<Vec<usize>> =
        circuit.violations.iter().map(|&r| supports.of(r)).collect();
    for s in utility_supports.iter().chain(&violation_supports) {
        link(s, &mut parent);
    }
    for group in exclusive {
        let ds: Vec<usize> = group
            .levels
            .iter()
            .filter_map(|l| decisions.iter().position(|d| d.level == *l))
            .collect();
        link(&ds, &mut parent);
    }
    if !evidence_support.is_empty() {
        let all: Vec<usize> = utility_supports
            .iter()
            .chain(&violation_supports)
            .chain(std::iter::once(&evidence_support))
            .flatten()
            .copied()
            .collect();
        link(&all, &mut parent);
    }
    // Components of the relevant decisions (those some root or decision AD depends on), each
    // with its roots. Utilities and constraints without decisions are constants, unless the
    // evidence depends on decisions: then every root belongs to the single component.
    let mut relevant = vec![false; decisions.len()];
    for &d in utility_supports
        .iter()
        .chain(&violation_supports)
        .chain(std::iter::once(&evidence_support))
        .flatten()
    {
        relevant[d] = true;
    }
    for group in exclusive {
        for l in &group.levels {
            if let Some(d) = decisions.iter().position(|d| d.level == *l) {
                relevant[d] = true;
            }
        }
    }
    let mut components: Vec<Component> = Vec::new();
    let mut component_of: FxHashMap<usize, usize> = FxHashMap::default();
    for d in (0..decisions.len()).filter(|&d| relevant[d]) {
        let r = find(&mut parent, d);
        let c = *component_of.entry(r).or_insert_with(|| {
            components.push(Component {
                decisions: Vec::new(),
                utilities: Vec::new(),
                violations: Vec::new(),
                evidence: circuit.evidence,
            });
            components.len() - 1
        });
        components[c].decisions.push(d);
    }
    let coupled = !evidence_support.is_empty();
    if coupled {
        // Only the evidence's component divides by P(e | σ); the others (decision ADs no root
        // depends on) must not see decisions outside them.
        let home = component_of[&find(&mut parent, evidence_support[0])];
        for (c, comp) in components.iter_mut().enumerate() {
            if c != home {
                comp.evidence = crate::circuit::bdd::TRUE;
            }
        }
    }
    let home = |support: &[usize], parent: &mut Vec<usize>| -> Option<usize> {
        match support.first() {
            Some(&d) => Some(component_of[&find(parent, d)]),
            None if coupled => Some(component_of[&find(parent, evidence_support[0])]),
            None => None,
        }
    };
    let mut constant = Vec::new();
    for ((u, &root), support) in gp
        .utilities
        .iter()
        .zip(&circuit.utilities)
        .zip(&utility_supports)
    {
        match home(support, &mut parent) {
            Some(c) => components[c].utilities.push((root, u.reward)),
            None => constant.push((root, u.reward)),
        }
    }
    let mut fixed_violations = Vec::new();
    for (&root, support) in circuit.violations.iter().zip(&violation_supports) {
        match home(support, &mut parent) {
            Some(c) => components[c].violations.push(root),
            None => fixed_violations.push(root),
        }
    }
    Partition {
        components,
        constant,
        fixed_violations,
        coupled,
    }
}

/// For every node reachable from the circuit's roots, the decisions (indices into the
/// decision list) its function depends on.
struct Supports {
    /// Bitset words per node of the flat circuit, `words` each.
    bits: Vec<u64>,
    words: usize,
    /// The flat index of each root.
    slot: FxHashMap<BddRef, usize>,
}

impl Supports {
    fn new(circuit: &Circuit, decisions: &[Decision]) -> Supports {
        let words = decisions.len().div_ceil(64).max(1);
        let mut decision_at = vec![None; circuit.vars.len()];
        for (k, d) in decisions.iter().enumerate() {
            decision_at[d.level as usize] = Some(k);
        }
        let roots = circuit.roots();
        let flat = Flat::new(circuit, &roots);
        let mut bits: Vec<u64> = vec![0; flat.len() * words];
        // Children come first: one ascending sweep.
        for i in 2..flat.len() {
            let n = flat.nodes[i];
            let (lo, hi) = (n.lo as usize, n.hi as usize);
            for k in 0..words {
                bits[i * words + k] = bits[lo * words + k] | bits[hi * words + k];
            }
            if let Some(d) = decision_at[n.level as usize] {
                bits[i * words + d / 64] |= 1 << (d % 64);
            }
        }
        let slot = roots
            .iter()
            .zip(&flat.roots)
            .map(|(&r, &i)| (r, i as usize))
            .collect();
        Supports { bits, words, slot }
    }

    fn of(&self, root: BddRef) -> Vec<usize> {
        let s = self.slot[&root];
        let row = &self.bits[s * self.words..(s + 1) * self.words];
        (0..self.words * 64)
            .filter(|&d| row[d / 64] >> (d % 64) & 1 == 1)
            .collect()
    }
}

fn no_strategy(gp: &GroundProgram) -> Diagnostic {
    let mut d = Diagnostic::new(
        ErrorClass::InconsistentEvidenceError,
        "tablog::dt::no_strategy",
        "no strategy is admissible: every one makes the evidence impossible or violates a constraint",
    )
    .help("check the evidence, the `ensure_true`/`ensure_false` rules and the decision ADs");
    if let Some((t, _)) = gp.evidence.first() {
        d = d.at(t.span, "evidence");
    } else if let Some((t, _)) = gp.constraints.first() {
        d = d.at(t.span, "constraint");
    }
    d
}

fn named(decisions: &[Decision], assignment: &[bool]) -> Vec<Literal> {
    sorted_choices(
        decisions
            .iter()
            .map(|d| Literal::new(d.term.clone(), assignment[d.level as usize]))
            .collect(),
    )
}

/// A strategy's choices as they are printed: sorted by printed name (false before true), one
/// per name.
pub fn sorted_choices(choices: Vec<Literal>) -> Vec<Literal> {
    let mut named: Vec<(String, Literal)> = choices
        .into_iter()
        .map(|c| (c.term.to_string(), c))
        .collect();
    named.sort_by(|a, b| (&a.0, a.1.value).cmp(&(&b.0, b.1.value)));
    named.dedup_by(|a, b| a.0 == b.0);
    named.into_iter().map(|(_, c)| c).collect()
}

/// The expected utility of a strategy (`assignment[level]` for each decision level; other
/// entries are ignored), or `None` when it is not admissible. Works on a circuit in any order.
pub fn expected_utility(gp: &GroundProgram, circuit: &Circuit, assignment: &[bool]) -> Option<f64> {
    let decisions = decisions(gp, circuit);
    for group in exclusive_groups(gp, &decisions) {
        if !group.admits(
            group
                .levels
                .iter()
                .filter(|&&l| assignment[l as usize])
                .count(),
        ) {
            return None;
        }
    }
    let mut w = weights(circuit);
    for d in &decisions {
        w[d.level as usize] = if assignment[d.level as usize] {
            1.0
        } else {
            0.0
        };
    }
    let mut roots = vec![circuit.evidence];
    roots.extend(&circuit.utilities);
    roots.extend(&circuit.violations);
    let values = evaluate::evaluate_roots(circuit, &Probability { weights: &w }, &roots);
    let z = values[0];
    let (utilities, violations) = values[1..].split_at(circuit.utilities.len());
    if z <= 0.0 || violations.iter().any(|&v| v > 0.0) {
        return None;
    }
    Some(
        gp.utilities
            .iter()
            .zip(utilities)
            .map(|(u, p)| u.reward * p / z)
            .sum(),
    )
}
