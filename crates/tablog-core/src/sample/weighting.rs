//! Likelihood weighting: a ground program with evidence → weighted worlds whose weighted
//! counts estimate `P(q | e)`.
//!
//! Two kinds of evidence are not left to chance:
//! - on a choice itself (a probabilistic fact's own node): its group draws only the heads the
//!   evidence allows, and the world's weight is their total probability;
//! - on an atom whose rules hold *private* choices (used by that rule alone, and by no query
//!   or evidence), as a noisy sensor's `fires :- fault, detects. fires :- noise.`: the private
//!   choices are not drawn; once the rest of the world is known, the atom takes its observed
//!   value and the world is weighted by that value's probability given the rest,
//!   `1 − Π(1 − q_b)` over the rules whose other literals hold, `q_b` the product of the
//!   rule's private choices' probabilities.
//!
//! Any other evidence is checked on the finished world, which weighs 0 when it fails (and is
//! drawn again, as by rejection).

use super::{improbable_evidence, record, Method, SampleOptions, Samples, Worlds};
use crate::diagnostics::Diagnostic;
use crate::ground::ground_program::{Lit, NodeKind, NO_HEAD};
use crate::pyrandom::PyRandom;

/// Evidence on an atom with private choices: per rule, its other literals and the
/// probability of its private ones.
struct Weighted {
    value: bool,
    rules: Vec<(Vec<Lit>, f64)>,
}

/// What the evidence fixes: per group, the heads it may draw (`None`: all) and whether it
/// is private to a weighted atom; per node, its weighted evidence.
struct Plan {
    allowed: Vec<Option<Vec<u32>>>,
    private: Vec<bool>,
    weighted: Vec<Option<Weighted>>,
}

pub(super) fn sample(
    worlds: &mut Worlds,
    options: &SampleOptions,
) -> Result<Samples, Vec<Diagnostic>> {
    let gp = worlds.gp;
    let plan = plan(worlds)?;
    let mut out = worlds.samples(Method::Likelihood);
    let mut rng = PyRandom::new(options.seed);
    let mut rejected_in_a_row = 0;
    while out.accepted < options.samples {
        worlds.check_budget(options, &out)?;
        let mut weight = 1.0;
        for &g in &worlds.groups {
            if plan.private[g as usize] {
                continue;
            }
            let group = &gp.groups[g as usize];
            let heads: Vec<u32> = match &plan.allowed[g as usize] {
                Some(allowed) => allowed.clone(),
                None => group.outcomes().collect(),
            };
            let mass: f64 = heads.iter().map(|&h| group.outcome_probability(h)).sum();
            weight *= mass;
            let u = rng.random() * mass;
            let mut acc = 0.0;
            worlds.chosen[g as usize] = *heads.last().unwrap_or(&NO_HEAD);
            for &h in &heads {
                acc += group.outcome_probability(h);
                if u < acc {
                    worlds.chosen[g as usize] = h;
                    break;
                }
            }
        }
        weight *= evaluate(worlds, &plan);
        if weight <= 0.0 || worlds.violations() > 0 {
            super::reject(gp, &mut out, &mut rejected_in_a_row, options)?;
            continue;
        }
        rejected_in_a_row = 0;
        record(&mut out, &worlds.query_values(), weight);
    }
    Ok(out)
}

/// Evaluates the world, weighted atoms by their likelihood: the product of those.
fn evaluate(worlds: &mut Worlds, plan: &Plan) -> f64 {
    let gp = worlds.gp;
    worlds.draws += 1;
    for &n in &worlds.choices {
        let NodeKind::Choice { group, index, .. } = gp.node(n).kind else {
            continue;
        };
        worlds.value[n.0 as usize] = worlds.chosen[group as usize] == index;
    }
    let mut likelihood = 1.0;
    for scc in &worlds.components {
        let weighted = match scc.as_slice() {
            [n] => plan.weighted[n.0 as usize].as_ref(),
            _ => None,
        };
        let Some(w) = weighted else {
            super::evaluate_component(gp, scc, &mut worlds.value);
            continue;
        };
        let holds = |l: &Lit| worlds.value[l.node().0 as usize] != l.is_neg();
        let mut missed = 1.0;
        for (context, q) in &w.rules {
            if context.iter().all(holds) {
                missed *= 1.0 - q;
            }
        }
        likelihood *= if w.value { 1.0 - missed } else { missed };
        worlds.value[scc[0].0 as usize] = w.value;
    }
    likelihood
}

fn plan(worlds: &Worlds) -> Result<Plan, Vec<Diagnostic>> {
    let gp = worlds.gp;
    let mut plan = Plan {
        allowed: vec![None; gp.groups.len()],
        private: vec![false; gp.groups.len()],
        weighted: (0..gp.nodes.len()).map(|_| None).collect(),
    };
    // How often each node is used: by bodies of relevant nodes, and as a target.
    let mut uses = vec![0u32; gp.nodes.len()];
    for n in gp.relevant_nodes() {
        for &b in &gp.node(n).bodies {
            for l in gp.bodies[b as usize].iter() {
                uses[l.node().0 as usize] += 1;
            }
        }
    }
    for t in gp.targets() {
        if let Some(l) = t.lit {
            uses[l.node().0 as usize] += 2;
        }
    }
    let cyclic: Vec<bool> = {
        let mut c = vec![false; gp.nodes.len()];
        for scc in &worlds.components {
            if gp.is_cyclic(scc) {
                scc.iter().for_each(|n| c[n.0 as usize] = true);
            }
        }
        c
    };
    // A private literal: its node is used once, by no target, and is a one-head choice or
    // an atom whose one rule is one private literal (`0.1::fault(C) :- component(C).` gives
    // `fault(c1)` one rule, its choice). Its probability and its choice's group.
    let private = |l: Lit| -> Option<(f64, u32)> {
        let mut l = l;
        let mut negated = false;
        loop {
            let n = l.node();
            negated ^= l.is_neg();
            if uses[n.0 as usize] != 1 {
                return None;
            }
            let node = gp.node(n);
            match node.kind {
                NodeKind::Choice { group, index, .. } => {
                    let g = &gp.groups[group as usize];
                    if g.members.len() != 1 {
                        return None;
                    }
                    let p = g.probs[index as usize];
                    return Some((if negated { 1.0 - p } else { p }, group));
                }
                _ if node.certain || node.bodies.len() != 1 => return None,
                _ => match gp.bodies[node.bodies[0] as usize][..] {
                    [only] => l = only,
                    _ => return None,
                },
            }
        }
    };
    for (t, value) in &gp.evidence {
        let Some(l) = t.lit else {
            continue;
        };
        let n = l.node();
        let value = *value != l.is_neg();
        let node = gp.node(n);
        if let NodeKind::Choice { group, index, .. } = node.kind {
            let heads = plan.allowed[group as usize]
                .take()
                .unwrap_or_else(|| gp.groups[group as usize].outcomes().collect());
            let kept: Vec<u32> = heads
                .into_iter()
                .filter(|&h| (h == index) == value)
                .collect();
            if kept.is_empty() {
                return Err(vec![improbable_evidence(gp, 0, 0)]);
            }
            plan.allowed[group as usize] = Some(kept);
            continue;
        }
        if cyclic[n.0 as usize] || node.certain || plan.weighted[n.0 as usize].is_some() {
            continue;
        }
        let mut rules = Vec::with_capacity(node.bodies.len());
        let mut privates = Vec::new();
        for &b in &node.bodies {
            let mut context = Vec::new();
            let mut q = 1.0;
            for &m in gp.bodies[b as usize].iter() {
                match private(m) {
                    Some((p, group)) => {
                        q *= p;
                        privates.push(group);
                    }
                    None => context.push(m),
                }
            }
            rules.push((context, q));
        }
        if privates.is_empty() {
            continue;
        }
        for g in privates {
            plan.private[g as usize] = true;
        }
        plan.weighted[n.0 as usize] = Some(Weighted { value, rules });
    }
    Ok(plan)
}
