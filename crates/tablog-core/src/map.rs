//! MAP inference: ground program + a circuit with the query facts' variables on its first levels
//! → the most probable joint assignment of the query atoms given the evidence.
//!
//! `argmax_q P(Q = q | e)`: one sweep of the evidence's flat circuit in the [`MapProduct`]
//! semiring, which maximises at the MAP levels and sums below them (max-product on the top
//! part, weighted counting in the chance sub-circuits), then one descent that reads off the
//! maximising assignment ([`flat::argmax_path`]). Query atoms
//! must be probabilistic facts (an atom defined by one probabilistic fact or clause instance,
//! possibly through `b :- a.` copies), or atoms whose value is certain.
//!
//! ProbLog 2.3's `problog map` instead sets each query atom separately to its more probable
//! value (`P(q | e) > 0.5`) and scores `Σ_q max(P(q | e), 1 − P(q | e))`; [`marginal_map`]
//! reproduces that on request.

use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::dt::{sorted_choices, Strategy};
use crate::evaluate;
use crate::evaluate::flat::{self, Flat};
use crate::evaluate::map_product::MapProduct;
use crate::evaluate::semiring::Probability;
use crate::ground::ground_program::{GroundProgram, GroupKind, NodeKind};
use crate::term::Literal;

/// How a query atom is assigned.
#[derive(Clone, Copy, Debug)]
enum Role {
    /// The variable of this choice group.
    Group(u32),
    /// The atom's value does not vary.
    Fixed(bool),
}

/// For each query: the choice group whose variable it is, or its fixed value.
fn roles(gp: &GroundProgram) -> Result<Vec<Role>, Vec<Diagnostic>> {
    let mut out = Vec::with_capacity(gp.queries.len());
    for q in &gp.queries {
        let Some(lit) = q.lit else {
            out.push(Role::Fixed(false));
            continue;
        };
        let node = gp.node(lit.node());
        if node.certain && !lit.is_neg() {
            out.push(Role::Fixed(true));
            continue;
        }
        // Follow `b :- a.` chains down to the probabilistic fact they copy.
        let mut fact_group = None;
        let mut current = lit;
        for _ in 0..gp.nodes.len() {
            if current.is_neg() {
                break;
            }
            match gp.node(current.node()).kind {
                NodeKind::Choice { group, .. } => {
                    let g = &gp.groups[group as usize];
                    if g.members.len() == 1 && g.kind != GroupKind::Decision {
                        fact_group = Some(group);
                    }
                    break;
                }
                _ => match gp.node(current.node()).bodies.as_slice() {
                    [b] if gp.bodies[*b as usize].len() == 1 => current = gp.bodies[*b as usize][0],
                    _ => break,
                },
            }
        }
        match fact_group {
            Some(g) => out.push(Role::Group(g)),
            None => {
                return Err(vec![Diagnostic::new(
                    ErrorClass::UnsupportedFeature,
                    "tablog::map::not_a_fact",
                    format!("MAP query `{}` is not a probabilistic fact", q.term),
                )
                .at(q.span, "queried here")
                .help("MAP assigns probabilistic facts (`p::a.`); query the facts a derived atom depends on")]);
            }
        }
    }
    Ok(out)
}

/// The choice groups of the MAP variables, in query order: the circuit's front groups.
pub fn map_groups(gp: &GroundProgram) -> Result<Vec<u32>, Vec<Diagnostic>> {
    let mut groups: Vec<u32> = roles(gp)?
        .into_iter()
        .filter_map(|r| {
            if let Role::Group(g) = r {
                Some(g)
            } else {
                None
            }
        })
        .collect();
    let mut seen = rustc_hash::FxHashSet::default();
    groups.retain(|g| seen.insert(*g));
    Ok(groups)
}

/// The most probable assignment of the queries given the evidence; the score is its
/// conditional probability. The circuit must have the groups of [`map_groups`] in front.
pub fn solve(gp: &GroundProgram, circuit: &Circuit) -> Result<Strategy, Vec<Diagnostic>> {
    evaluate::check_weights(gp, circuit, false)?;
    let roles = roles(gp)?;
    let w: Vec<f64> = circuit.vars.iter().map(|v| v.weight).collect();
    let k = circuit.front_levels;
    let flat = Flat::new(circuit, &[circuit.evidence]);
    let probability = Probability { weights: &w };
    let mut max = flat::sweep(&flat, &probability);
    let z = flat::root_value(&flat, &probability, &max, 0);
    if flat.roots[0] == 0 || z <= 0.0 {
        return Err(vec![inconsistent(gp)]);
    }
    let semiring = MapProduct {
        probability: Probability { weights: &w },
        map_levels: k,
    };
    // Below the MAP levels the semiring sums: the probabilities are its values there.
    let map_nodes = (2..flat.len()).filter(|&i| flat.nodes[i].level < k);
    flat::sweep_nodes(&flat, &semiring, &mut max, map_nodes);
    let best = flat::root_value(&flat, &semiring, &max, 0);
    // Descend along a maximising path; skipped levels take their more probable value.
    let mut assignment: Vec<bool> = (0..k).map(|l| w[l as usize] > 0.5).collect();
    for (level, take_hi) in flat::argmax_path(&flat, &semiring, &max, 0) {
        assignment[level as usize] = take_hi;
    }
    let level_of_group = |g: u32| (0..k).find(|&l| circuit.vars[l as usize].group == g);
    let choices: Vec<Literal> = gp
        .queries
        .iter()
        .zip(&roles)
        .map(|(q, r)| {
            let v = match *r {
                Role::Fixed(v) => v,
                Role::Group(g) => level_of_group(g)
                    .map(|l| assignment[l as usize])
                    .unwrap_or(false),
            };
            Literal::new(q.term.clone(), v)
        })
        .collect();
    Ok(Strategy {
        upper_bound: None,
        choices: sorted_choices(choices),
        score: best / z,
        exact: true,
        evaluated: 0,
        components: 0,
        circuit_nodes: 0,
    })
}

fn inconsistent(gp: &GroundProgram) -> Diagnostic {
    let mut d = Diagnostic::new(
        ErrorClass::InconsistentEvidenceError,
        "tablog::map::inconsistent_evidence",
        "inconsistent evidence: the evidence has probability 0",
    )
    .help("evidence must be possible in at least one world");
    if let Some((t, _)) = gp.evidence.first() {
        d = d.at(t.span, "evidence");
    }
    d
}

/// ProbLog 2.3's `problog map`: each query set to 1 iff `P(q | e) > 0.5`, scored by the sum of
/// the chosen values' probabilities. `marginals` are the queries' conditional probabilities.
pub fn marginal_map(gp: &GroundProgram, marginals: &[f64]) -> Result<Strategy, Vec<Diagnostic>> {
    roles(gp)?;
    let mut choices = Vec::new();
    let mut score = 0.0;
    for (q, &p) in gp.queries.iter().zip(marginals) {
        let v = p > 0.5;
        score += if v { p } else { 1.0 - p };
        choices.push(Literal::new(q.term.clone(), v));
    }
    Ok(Strategy {
        upper_bound: None,
        choices: sorted_choices(choices),
        score,
        exact: false,
        evaluated: 0,
        components: 0,
        circuit_nodes: 0,
    })
}
