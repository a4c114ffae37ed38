//! Evaluation: [`Circuit`] + weights → values of its roots, through a [`Semiring`].
//!
//! Every evaluation of a circuit goes through one representation and one evaluator
//! ([`flat`]): the BDD nodes reachable from the roots are copied once into an index arena
//! whose children precede their parents, and one ascending sweep computes every node's value
//! in a semiring. The semirings have a file each: probabilities and log-probabilities
//! ([`semiring`]), the max-product of MPE ([`max_product`]), the max-then-sum of joint MAP
//! ([`map_product`]) and the DT search's bounds over free decisions ([`bounds`]); the max
//! semirings read their maximiser off a descent over the same arena.
//!
//! For queries, one sweep evaluates the evidence `E` and every compiled query `q`;
//! `WMC(q ∧ E)` then comes from a paired count over `q` and `E` ([`joint`]), or, for queries
//! that are single variables, from one descending (differential) pass over `E`; then
//! P(q | e) = WMC(q ∧ e) / WMC(e).

pub mod bounds;
pub mod flat;
pub mod joint;
pub mod map_product;
pub mod max_product;
pub mod semiring;

use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::{GroundProgram, GroupKind};
use flat::Flat;
use semiring::{LogProbability, Probability, Semiring};

/// Evaluates every node reachable from `roots` bottom-up; returns the value of each root.
pub fn evaluate_roots<S: Semiring>(circuit: &Circuit, s: &S, roots: &[u32]) -> Vec<S::Value> {
    let flat = Flat::new(circuit, roots);
    let value = flat::sweep(&flat, s);
    flat::root_values(&flat, s, &value)
}

/// The downward (differential) pass: for each requested level `l` (sorted), the weighted count
/// of `x_l ∧ root` — for all requested variables in one sweep from the root (a flat index)
/// down, given every node's upward `value`. Needs a normalised semiring (skipped variables then
/// contribute a factor of one). Returns the marginals and the number of nodes below the root.
pub fn variable_marginals<S: Semiring>(
    flat: &Flat,
    s: &S,
    value: &[S::Value],
    root: u32,
    levels: &[u32],
) -> (Vec<S::Value>, usize) {
    assert!(
        s.normalised(),
        "the downward pass assumes normalised weights"
    );
    let seen = flat.reachable(&[root]);
    let mut down = vec![s.zero(); flat.len()];
    let mut out = vec![s.zero(); levels.len()];
    // Requested levels strictly between `from` and `to` see this flow with x true.
    let skipped = |out: &mut Vec<S::Value>, from: i64, to: u32, flow: S::Value| {
        let start = levels.partition_point(|&l| (l as i64) <= from);
        for (k, &l) in levels.iter().enumerate().skip(start) {
            if l >= to {
                break;
            }
            out[k] = s.plus(out[k], s.times(s.weights(l).0, flow));
        }
    };
    skipped(
        &mut out,
        -1,
        flat.nodes[root as usize].level,
        value[root as usize],
    );
    down[root as usize] = s.one();
    let mut nodes = 0;
    for i in (2..flat.len()).rev() {
        if !seen[i] {
            continue;
        }
        nodes += 1;
        let n = flat.nodes[i];
        let (level, hi, lo) = (n.level, n.hi as usize, n.lo as usize);
        let (wt, wf) = s.weights(level);
        let d = down[i];
        let hi_flow = s.times(s.times(d, wt), value[hi]);
        let lo_flow = s.times(s.times(d, wf), value[lo]);
        if let Ok(k) = levels.binary_search(&level) {
            out[k] = s.plus(out[k], hi_flow);
        }
        skipped(&mut out, level as i64, flat.nodes[hi].level, hi_flow);
        skipped(&mut out, level as i64, flat.nodes[lo].level, lo_flow);
        down[hi] = s.plus(down[hi], s.times(d, wt));
        down[lo] = s.plus(down[lo], s.times(d, wf));
    }
    (out, nodes)
}

/// `P(q ∧ e)` for every query, as semiring values: a paired count over `q` and `e` for
/// compiled queries ([`joint::PairCounter`]: the conjunction is never built), the downward
/// pass for single-variable queries, both over one flat circuit and its upward sweep. Needs a
/// normalised semiring. `None` when `accept` rejects `P(e)` (checked before any query is
/// counted). Also returns the number of edges evaluated (two per node of each sweep and per
/// pair counted).
fn joint_values<S: Semiring>(
    circuit: &Circuit,
    flat: &Flat,
    s: &S,
    accept: impl Fn(S::Value) -> bool,
    negate: impl Fn(S::Value, S::Value) -> S::Value,
) -> Option<(Vec<S::Value>, u64)> {
    let value = flat::sweep(flat, s);
    let mut edges = 2 * (flat.len() - 2) as u64;
    let e = flat.roots[0];
    if !accept(value[e as usize]) {
        return None;
    }
    let mut counter = joint::PairCounter::new(flat, s, &value);
    let up: Vec<S::Value> = std::iter::once(value[e as usize])
        .chain(flat.roots[1..].iter().map(|&q| counter.count(s, q, e)))
        .collect();
    let mut levels: Vec<u32> = circuit
        .query_vars
        .iter()
        .flatten()
        .map(|&(l, _)| l)
        .collect();
    levels.sort_unstable();
    levels.dedup();
    edges += 2 * counter.pairs;
    let marginals = if levels.is_empty() {
        Vec::new()
    } else {
        let (marginals, nodes) = variable_marginals(flat, s, &value, e, &levels);
        // An upward and a downward sweep over E.
        edges += 4 * nodes as u64;
        marginals
    };
    let mut next_root = 1;
    let mut out = vec![up[0]];
    for v in &circuit.query_vars {
        match *v {
            None => {
                out.push(up[next_root]);
                next_root += 1;
            }
            Some((l, positive)) => {
                let m = marginals[levels.binary_search(&l).expect("requested level")];
                out.push(if positive { m } else { negate(up[0], m) });
            }
        }
    }
    Some((out, edges))
}

/// Conditional probability of every query given the evidence.
pub fn probabilities(gp: &GroundProgram, circuit: &Circuit) -> Result<Vec<f64>, Vec<Diagnostic>> {
    probabilities_counted(gp, circuit).map(|(p, _)| p)
}

/// [`probabilities`] and the number of circuit edges evaluated (for `-v`: edges per second).
pub fn probabilities_counted(
    gp: &GroundProgram,
    circuit: &Circuit,
) -> Result<(Vec<f64>, u64), Vec<Diagnostic>> {
    let flat = query_flat(gp, circuit)?;
    let weights: Vec<f64> = circuit.vars.iter().map(|v| v.weight).collect();
    if let Some((values, edges)) = joint_values(
        circuit,
        &flat,
        &Probability { weights: &weights },
        |z| z > 1e-250,
        |z, m| z - m,
    ) {
        return Ok((
            values[1..]
                .iter()
                .map(|&v| (v / values[0]).clamp(0.0, 1.0))
                .collect(),
            edges,
        ));
    }
    // P(e) is tiny (many evidence atoms): redo the sweep in log space, where it cannot underflow.
    let (logs, edges) = log_values(gp, circuit, &flat)?;
    Ok((
        logs.iter().map(|&v| v.exp().clamp(0.0, 1.0)).collect(),
        edges,
    ))
}

/// `ln P(q | e)` of every query, computed in log space throughout (`--logspace`): products of
/// thousands of factors do not underflow. Also the number of circuit edges evaluated.
pub fn log_probabilities_counted(
    gp: &GroundProgram,
    circuit: &Circuit,
) -> Result<(Vec<f64>, u64), Vec<Diagnostic>> {
    let flat = query_flat(gp, circuit)?;
    log_values(gp, circuit, &flat)
}

/// The flat circuit of the evidence and the compiled queries (the single-variable queries are
/// read off the evidence), once the weights they use are checked ([`check_weights`]).
fn query_flat(gp: &GroundProgram, circuit: &Circuit) -> Result<Flat, Vec<Diagnostic>> {
    let mut roots = vec![circuit.evidence];
    roots.extend(
        circuit
            .queries
            .iter()
            .zip(&circuit.query_vars)
            .filter(|(_, v)| v.is_none())
            .map(|(&r, _)| r),
    );
    let flat = Flat::new(circuit, &roots);
    if circuit.utilities.is_empty() && circuit.violations.is_empty() {
        // These roots and the variables' nodes are all the circuit's roots reach.
        let mut used = vec![false; circuit.vars.len()];
        for n in &flat.nodes[2..] {
            used[n.level as usize] = true;
        }
        for &(l, _) in circuit.query_vars.iter().flatten() {
            used[l as usize] = true;
        }
        check_used_weights(gp, circuit, &used, false)?;
    } else {
        check_weights(gp, circuit, false)?;
    }
    Ok(flat)
}

fn log_values(
    gp: &GroundProgram,
    circuit: &Circuit,
    flat: &Flat,
) -> Result<(Vec<f64>, u64), Vec<Diagnostic>> {
    let weights: Vec<f64> = circuit.vars.iter().map(|v| v.weight).collect();
    let (logs, edges) = joint_values(
        circuit,
        flat,
        &LogProbability::new(&weights),
        |_| true,
        |z, m| z + (-(m - z).exp()).ln_1p(),
    )
    .expect("every P(e) accepted");
    let z = logs[0];
    if z == f64::NEG_INFINITY || circuit.evidence == crate::circuit::bdd::FALSE {
        return Err(vec![inconsistent_evidence(gp)]);
    }
    Ok((logs[1..].iter().map(|&v| (v - z).min(0.0)).collect(), edges))
}

pub(crate) fn inconsistent_evidence(gp: &GroundProgram) -> Diagnostic {
    let mut names: Vec<String> = gp
        .evidence
        .iter()
        .take(5)
        .map(|(t, v)| {
            if *v {
                t.name()
            } else {
                format!("\\+{}", t.term)
            }
        })
        .collect();
    if gp.evidence.len() > 5 {
        names.push(format!("... ({} atoms in all)", gp.evidence.len()));
    }
    let mut d = Diagnostic::new(
        ErrorClass::InconsistentEvidenceError,
        "tablog::evaluate::inconsistent_evidence",
        format!(
            "inconsistent evidence: the evidence {} has probability 0",
            names.join(", ")
        ),
    )
    .help("evidence must be possible in at least one world");
    if let Some((t, _)) = gp.evidence.first() {
        d = d.at(t.span, "evidence");
    }
    d
}

/// Errors for a variable without a weight that the roots use: a learnable parameter without a
/// start value, or (unless `decisions_allowed`, as in DTProbLog) a decision.
pub fn check_weights(
    gp: &GroundProgram,
    circuit: &Circuit,
    decisions_allowed: bool,
) -> Result<(), Vec<Diagnostic>> {
    let roots = circuit.roots();
    let seen = circuit.bdd.reachable(&roots);
    let mut used = vec![false; circuit.vars.len()];
    for (i, n) in circuit.bdd.nodes.iter().enumerate().skip(2) {
        if seen[i] {
            used[n.level as usize] = true;
        }
    }
    check_used_weights(gp, circuit, &used, decisions_allowed)
}

/// [`check_weights`] for the levels marked in `used`.
fn check_used_weights(
    gp: &GroundProgram,
    circuit: &Circuit,
    used: &[bool],
    decisions_allowed: bool,
) -> Result<(), Vec<Diagnostic>> {
    for (level, v) in circuit.vars.iter().enumerate() {
        let g = &gp.groups[v.group as usize];
        if decisions_allowed && g.kind == GroupKind::Decision {
            continue;
        }
        if used[level] && v.weight.is_nan() {
            let (message, help) = match g.kind {
                GroupKind::Decision => (
                    format!(
                        "`{}` is a decision: probabilistic inference needs a strategy",
                        gp.node_name(v.node)
                    ),
                    "run `tablog dt FILE` to find the best strategy",
                ),
                _ => (
                    format!(
                        "the learnable parameter of `{}` has no start value",
                        gp.node_name(v.node)
                    ),
                    "give a start value `t(0.5)::...`, or learn it with `tablog lfi`",
                ),
            };
            return Err(vec![Diagnostic::new(
                ErrorClass::InvalidValue,
                "tablog::evaluate::no_weight",
                message,
            )
            .help(help)]);
        }
    }
    Ok(())
}
