//! DTProbLog: ground program with decisions and utilities + its [`Circuit`] → the strategy of
//! maximum expected utility (MEU).
//!
//! A strategy σ sets every ground decision to 0 or 1; its expected utility is
//! `EU(σ) = Σ_u r_u · P(u ∧ e | σ) / P(e | σ)`. It is admissible when every decision AD has
//! exactly one head chosen, no `ensure_false` (and no failing `ensure_true`) is possible under
//! σ and the evidence, and `P(e | σ) > 0` (ProbLog 2.3 stops with an error there instead).
//!
//! The exact solver ([`solve_exact`]) never enumerates strategies. The circuit is compiled with
//! the decision variables on the first levels, so every root splits into a decision part on
//! top and chance sub-circuits below it. Each root becomes an ADD over the decisions whose
//! leaves are the weighted counts of those sub-circuits; the utilities' ADDs are summed, divided
//! by the evidence's, masked by the constraints, and the best leaf is found in one pass. The
//! cost is the size of these ADDs: strategies that lead to the same sub-circuits share one
//! leaf, and decisions a utility does not depend on do not appear in its ADD at all. Local
//! search ([`solve_local`]) evaluates single flips on a circuit compiled in any order.

pub mod add;

use crate::circuit::bdd::{BddRef, FALSE, TERMINAL};
use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate;
use crate::evaluate::semiring::Probability;
use crate::ground::ground_program::{GroundProgram, GroupKind, NodeKind};
use add::{Add, AddRef};
use rustc_hash::FxHashMap;

/// One ground decision: the atom it makes true and its circuit level.
#[derive(Clone, Debug)]
pub struct Decision {
    pub name: String,
    pub level: u32,
    pub group: u32,
}

/// The answer of a DTProbLog run.
#[derive(Clone, Debug)]
pub struct Strategy {
    /// Every ground decision and its value, sorted by name.
    pub choices: Vec<(String, bool)>,
    pub score: f64,
    /// False for local search (a local optimum).
    pub exact: bool,
    /// Strategies evaluated one by one (local search), or 0.
    pub evaluated: usize,
    /// Nodes of the score ADD (exact solver), or 0.
    pub add_nodes: usize,
}

/// The decision groups in creation order: the solver's decisions-first variable order.
pub fn decision_groups(gp: &GroundProgram) -> Vec<u32> {
    (0..gp.groups.len() as u32).filter(|&g| gp.groups[g as usize].kind == GroupKind::Decision).collect()
}

/// The circuit's decision variables, by level.
pub fn decisions(gp: &GroundProgram, circuit: &Circuit) -> Vec<Decision> {
    circuit
        .vars
        .iter()
        .enumerate()
        .filter(|(_, v)| gp.groups[v.group as usize].kind == GroupKind::Decision)
        .map(|(level, v)| {
            let name = match gp.node(v.node).kind {
                NodeKind::Choice { head, .. } => gp.key_name(head),
                _ => gp.node_name(v.node),
            };
            Decision { name, level: level as u32, group: v.group }
        })
        .collect()
}

/// Decision ADs with two or more heads in the circuit: exactly one of their levels is chosen.
fn exclusive_groups(decisions: &[Decision]) -> Vec<Vec<u32>> {
    let mut by_group: FxHashMap<u32, Vec<u32>> = FxHashMap::default();
    for d in decisions {
        by_group.entry(d.group).or_default().push(d.level);
    }
    let mut groups: Vec<Vec<u32>> = by_group.into_values().filter(|l| l.len() > 1).collect();
    groups.iter_mut().for_each(|l| l.sort_unstable());
    groups.sort();
    groups
}

fn weights(circuit: &Circuit) -> Vec<f64> {
    circuit.vars.iter().map(|v| v.weight).collect()
}

/// Converts the decision part of a decisions-first circuit into ADDs.
struct Frontier<'a> {
    circuit: &'a Circuit<'a>,
    /// Weighted count of every chance-level node reachable from the roots.
    value: Vec<f64>,
    add: Add,
}

impl Frontier<'_> {
    /// The ADD of `map(value of the chance sub-circuit)` over the decisions above it.
    fn convert(&mut self, root: BddRef, map: &dyn Fn(BddRef, f64) -> f64) -> AddRef {
        let mut memo: FxHashMap<BddRef, AddRef> = FxHashMap::default();
        self.convert_rec(root, map, &mut memo)
    }

    fn convert_rec(&mut self, f: BddRef, map: &dyn Fn(BddRef, f64) -> f64, memo: &mut FxHashMap<BddRef, AddRef>) -> AddRef {
        let n = self.circuit.bdd.nodes[f as usize];
        if n.level == TERMINAL || n.level >= self.circuit.front_levels {
            let v = map(f, self.value[f as usize]);
            return self.add.leaf(v);
        }
        if let Some(&r) = memo.get(&f) {
            return r;
        }
        let lo = self.convert_rec(n.lo, map, memo);
        let hi = self.convert_rec(n.hi, map, memo);
        let r = self.add.node(n.level, lo, hi);
        memo.insert(f, r);
        r
    }

    /// 1 where exactly one of `levels` (sorted) is true, else 0.
    fn exactly_one(&mut self, levels: &[u32]) -> AddRef {
        let (zero, one) = (self.add.leaf(0.0), self.add.leaf(1.0));
        let (mut none, mut exactly) = (one, zero);
        for &l in levels.iter().rev() {
            let new_none = self.add.node(l, none, zero);
            let new_exactly = self.add.node(l, exactly, none);
            none = new_none;
            exactly = new_exactly;
        }
        exactly
    }
}

/// The exact MEU strategy. The circuit must have been compiled with the decision groups of
/// [`decision_groups`] as its front groups.
pub fn solve_exact(gp: &GroundProgram, circuit: &Circuit) -> Result<Strategy, Vec<Diagnostic>> {
    evaluate::check_weights(gp, circuit, true)?;
    let decisions = decisions(gp, circuit);
    debug_assert!(decisions.iter().all(|d| d.level < circuit.front_levels), "decisions come first");
    let w = weights(circuit);
    let (value, _) = evaluate::upward(circuit, &Probability { weights: &w }, &circuit.roots());
    let mut fr = Frontier { circuit, value, add: Add::new() };
    let mut numerator = fr.add.leaf(0.0);
    for (u, &root) in gp.utilities.iter().zip(&circuit.utilities) {
        let r = u.reward;
        let a = fr.convert(root, &|_, p| r * p);
        numerator = fr.add.apply(numerator, a, &|x, y| x + y);
    }
    let evidence = fr.convert(circuit.evidence, &|_, p| p);
    let mut score = fr.add.apply(numerator, evidence, &|n, z| if z > 0.0 { n / z } else { f64::NEG_INFINITY });
    let mut masks: Vec<AddRef> = Vec::new();
    for levels in exclusive_groups(&decisions) {
        masks.push(fr.exactly_one(&levels));
    }
    for &v in &circuit.violations {
        masks.push(fr.convert(v, &|f, _| if f == FALSE { 1.0 } else { 0.0 }));
    }
    for m in masks {
        score = fr.add.apply(score, m, &|s, ok| if ok > 0.0 { s } else { f64::NEG_INFINITY });
    }
    let (best, path) = fr.add.argmax(score, 1e-12);
    if best == f64::NEG_INFINITY {
        return Err(vec![no_strategy(gp)]);
    }
    let mut assignment = vec![false; circuit.vars.len()];
    for (level, v) in path {
        assignment[level as usize] = v;
    }
    Ok(Strategy { choices: named(&decisions, &assignment), score: best, exact: true, evaluated: 0, add_nodes: fr.add.size(score) })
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

fn named(decisions: &[Decision], assignment: &[bool]) -> Vec<(String, bool)> {
    let mut out: Vec<(String, bool)> = decisions.iter().map(|d| (d.name.clone(), assignment[d.level as usize])).collect();
    out.sort();
    out.dedup_by(|a, b| a.0 == b.0);
    out
}

/// The expected utility of a strategy (`assignment[level]` for each decision level; other
/// entries are ignored), or `None` when it is not admissible. Works on a circuit in any order.
pub fn expected_utility(gp: &GroundProgram, circuit: &Circuit, assignment: &[bool]) -> Option<f64> {
    let decisions = decisions(gp, circuit);
    for levels in exclusive_groups(&decisions) {
        if levels.iter().filter(|&&l| assignment[l as usize]).count() != 1 {
            return None;
        }
    }
    let is_decision: Vec<bool> = circuit.vars.iter().map(|v| gp.groups[v.group as usize].kind == GroupKind::Decision).collect();
    if circuit.violations.iter().any(|&v| possible(circuit, v, &is_decision, assignment)) {
        return None;
    }
    let mut w = weights(circuit);
    for d in &decisions {
        w[d.level as usize] = if assignment[d.level as usize] { 1.0 } else { 0.0 };
    }
    let mut roots = vec![circuit.evidence];
    roots.extend(&circuit.utilities);
    let values = evaluate::evaluate_roots(circuit, &Probability { weights: &w }, &roots);
    let z = values[0];
    if z <= 0.0 {
        return None;
    }
    Some(gp.utilities.iter().zip(&values[1..]).map(|(u, p)| u.reward * p / z).sum())
}

/// Whether `root` has a satisfying world under the decisions fixed by `assignment`.
fn possible(circuit: &Circuit, root: BddRef, is_decision: &[bool], assignment: &[bool]) -> bool {
    let bdd = &circuit.bdd;
    let seen = bdd.reachable(&[root]);
    let mut sat = vec![false; bdd.nodes.len()];
    sat[1] = true;
    for i in 2..=root as usize {
        if !seen[i] {
            continue;
        }
        let n = bdd.nodes[i];
        let l = n.level as usize;
        sat[i] = if is_decision[l] { if assignment[l] { sat[n.hi as usize] } else { sat[n.lo as usize] } } else { sat[n.lo as usize] || sat[n.hi as usize] };
    }
    sat[root as usize]
}

/// Greedy single-flip local search, started (as ProbLog does) from "every decision with a
/// positive utility of its own is taken". Choosing a head of a decision AD clears the others,
/// so the exactly-one constraint can be kept while moving. Stops at a local optimum.
pub fn solve_local(gp: &GroundProgram, circuit: &Circuit) -> Result<Strategy, Vec<Diagnostic>> {
    evaluate::check_weights(gp, circuit, true)?;
    let decisions = decisions(gp, circuit);
    let mut assignment = vec![false; circuit.vars.len()];
    for d in &decisions {
        assignment[d.level as usize] = gp.utilities.iter().any(|u| u.positive && u.reward > 0.0 && u.target.name == d.name);
    }
    let exclusive = exclusive_groups(&decisions);
    for levels in &exclusive {
        if levels.iter().filter(|&&l| assignment[l as usize]).count() != 1 {
            levels.iter().for_each(|&l| assignment[l as usize] = false);
            assignment[levels[0] as usize] = true;
        }
    }
    let score_of = |a: &[bool]| expected_utility(gp, circuit, a).unwrap_or(f64::NEG_INFINITY);
    let mut best = score_of(&assignment);
    let mut evaluated = 1;
    let mut last_update: Option<usize> = None;
    'search: loop {
        let mut improved = false;
        for (i, d) in decisions.iter().enumerate() {
            if last_update == Some(i) {
                break 'search;
            }
            let mut candidate = assignment.clone();
            let l = d.level as usize;
            candidate[l] = !candidate[l];
            if candidate[l] {
                if let Some(group) = exclusive.iter().find(|g| g.contains(&d.level)) {
                    group.iter().filter(|&&o| o != d.level).for_each(|&o| candidate[o as usize] = false);
                }
            }
            let s = score_of(&candidate);
            evaluated += 1;
            if s > best {
                best = s;
                assignment = candidate;
                last_update = Some(i);
                improved = true;
            }
        }
        if !improved {
            break;
        }
    }
    if best == f64::NEG_INFINITY {
        return Err(vec![no_strategy(gp)]);
    }
    Ok(Strategy { choices: named(&decisions, &assignment), score: best, exact: false, evaluated, add_nodes: 0 })
}
