//! Evaluation: [`Circuit`] + weights → values of its roots, through a [`Semiring`].
//!
//! One ascending sweep over the shared BDD evaluates every node reachable from any root, so all
//! queries (each `q ∧ E`) and the evidence `E` get their weighted model counts from the same
//! pass; then P(q | e) = WMC(q ∧ e) / WMC(e).

pub mod semiring;

use crate::circuit::bdd::TERMINAL;
use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::{GroundProgram, GroupKind};
use semiring::{LogProbability, Probability, Semiring};

/// Evaluates every node reachable from `roots` bottom-up; returns the value of each root.
pub fn evaluate_roots<S: Semiring>(circuit: &Circuit, s: &S, roots: &[u32]) -> Vec<S::Value> {
    let bdd = &circuit.bdd;
    let nvars = circuit.vars.len() as u32;
    let seen = bdd.reachable(roots);
    let mut value = vec![s.zero(); bdd.nodes.len()];
    value[1] = s.one();
    // Factor for the variables strictly between two levels (1 for normalised semirings).
    let gap = |from: u32, to: u32| {
        let mut acc = s.one();
        if !s.normalised() {
            let to = if to == TERMINAL { nvars } else { to };
            for l in from..to {
                let (t, f) = s.weights(l);
                acc = s.times(acc, s.plus(t, f));
            }
        }
        acc
    };
    for i in 2..bdd.nodes.len() {
        if !seen[i] {
            continue;
        }
        let n = bdd.nodes[i];
        let (wt, wf) = s.weights(n.level);
        let hi = s.times(gap(n.level + 1, bdd.level(n.hi)), value[n.hi as usize]);
        let lo = s.times(gap(n.level + 1, bdd.level(n.lo)), value[n.lo as usize]);
        value[i] = s.plus(s.times(wt, hi), s.times(wf, lo));
    }
    roots.iter().map(|&r| s.times(gap(0, bdd.level(r)), value[r as usize])).collect()
}

/// Conditional probability of every query given the evidence.
pub fn probabilities(gp: &GroundProgram, circuit: &Circuit) -> Result<Vec<f64>, Vec<Diagnostic>> {
    check_weights(gp, circuit)?;
    let weights: Vec<f64> = circuit.vars.iter().map(|v| v.weight).collect();
    let roots = circuit.roots();
    let values = evaluate_roots(circuit, &Probability { weights: &weights }, &roots);
    if values[0] > 1e-250 {
        return Ok(values[1..].iter().map(|&v| (v / values[0]).clamp(0.0, 1.0)).collect());
    }
    // P(e) is tiny (many evidence atoms): redo the sweep in log space, where it cannot underflow.
    let logs = evaluate_roots(circuit, &LogProbability { weights: &weights }, &roots);
    let z = logs[0];
    if z == f64::NEG_INFINITY || circuit.evidence == crate::circuit::bdd::FALSE {
        let mut names: Vec<String> = gp.evidence.iter().take(5).map(|(t, v)| if *v { t.name.clone() } else { format!("\\+{}", t.name) }).collect();
        if gp.evidence.len() > 5 {
            names.push(format!("... ({} atoms in all)", gp.evidence.len()));
        }
        let mut d = Diagnostic::new(
            ErrorClass::InconsistentEvidenceError,
            "tablog::evaluate::inconsistent_evidence",
            format!("inconsistent evidence: the evidence {} has probability 0", names.join(", ")),
        )
        .help("evidence must be possible in at least one world");
        if let Some((t, _)) = gp.evidence.first() {
            d = d.at(t.span, "evidence");
        }
        return Err(vec![d]);
    }
    Ok(logs[1..].iter().map(|&v| (v - z).exp().clamp(0.0, 1.0)).collect())
}

fn check_weights(gp: &GroundProgram, circuit: &Circuit) -> Result<(), Vec<Diagnostic>> {
    let roots = circuit.roots();
    let seen = circuit.bdd.reachable(&roots);
    let mut used = vec![false; circuit.vars.len()];
    for (i, n) in circuit.bdd.nodes.iter().enumerate().skip(2) {
        if seen[i] {
            used[n.level as usize] = true;
        }
    }
    for (level, v) in circuit.vars.iter().enumerate() {
        if used[level] && v.weight.is_nan() {
            let g = &gp.groups[v.group as usize];
            let (message, help) = match g.kind {
                GroupKind::Decision => (
                    format!("`{}` is a decision: probabilistic inference needs a strategy", gp.node_name(v.node)),
                    "run `tablog dt FILE` to find the best strategy",
                ),
                _ => (
                    format!("the learnable parameter of `{}` has no start value", gp.node_name(v.node)),
                    "give a start value `t(0.5)::...`, or learn it with `tablog lfi`",
                ),
            };
            return Err(vec![Diagnostic::new(ErrorClass::InvalidValue, "tablog::evaluate::no_weight", message).help(help)]);
        }
    }
    Ok(())
}
