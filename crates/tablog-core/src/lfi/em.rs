//! One EM iteration's arithmetic: current parameters → circuit weights → expected counts →
//! updated parameters, following ProbLog 2.3's estimator (its flooring of small conditionals,
//! its convergence score and its normalisation of ADs).

use super::instances::Instance;
use super::plan::ExamplePlan;
use super::Tunable;
use crate::evaluate::flat::{self, Flat};
use crate::evaluate::semiring::LogProbability;
use crate::ground::ground_program::NodeId;
use rustc_hash::FxHashMap;

/// Natural logarithm of every root's weighted count (the flat circuit's roots, in order).
pub(super) fn log_values(flat: &Flat, weights: &[f64]) -> Vec<f64> {
    let semiring = LogProbability::new(weights);
    let value = flat::sweep(flat, &semiring);
    flat::root_values(flat, &semiring, &value)
}

/// Current parameter values: per tunable, values by key (in order of first appearance).
/// Like ProbLog's weights, a keyed tunable holds one value for every key (under the empty
/// key, normalised with its AD) until the first update of a key of its own.
pub(super) struct Params {
    pub(super) values: Vec<Vec<(String, f64)>>,
    pub(super) starts: Vec<f64>,
    pub(super) keyed: Vec<bool>,
}

impl Params {
    pub(super) fn new(tunables: &[Tunable]) -> Params {
        Params {
            values: tunables
                .iter()
                .map(|t| vec![(String::new(), t.start)])
                .collect(),
            starts: tunables.iter().map(|t| t.start).collect(),
            keyed: tunables.iter().map(|t| !t.key_vars.is_empty()).collect(),
        }
    }

    pub(super) fn get(&self, t: usize, key: &str) -> f64 {
        match self.values[t].as_slice() {
            [(k, v)] if self.keyed[t] && k.is_empty() => *v,
            vals => vals
                .iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| *v)
                .unwrap_or(self.starts[t]),
        }
    }

    pub(super) fn set(&mut self, t: usize, key: &str, v: f64) {
        let vals = &mut self.values[t];
        if self.keyed[t] && !key.is_empty() {
            vals.retain(|(k, _)| !k.is_empty());
        }
        match vals.iter_mut().find(|(k, _)| k == key) {
            Some(slot) => slot.1 = v,
            None => vals.push((key.to_string(), v)),
        }
    }

    /// The M step; returns ProbLog's convergence score (Σ log of the updated parameters).
    pub(super) fn update(&mut self, counts: &Counts) -> f64 {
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
    pub(super) fn normalize(&mut self, tunables: &[Tunable]) {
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
pub(super) fn head_probabilities(
    instances: &[Instance],
    keys: &[String],
    params: &Params,
) -> Vec<Vec<f64>> {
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
pub(super) fn level_weights(
    vars: &[crate::circuit::Variable],
    level_of: &FxHashMap<NodeId, usize>,
    instances: &[Instance],
    probs: &[Vec<f64>],
    absent: &[&(usize, Vec<NodeId>)],
) -> Vec<f64> {
    let mut weights: Vec<f64> = vars.iter().map(|v| v.weight).collect();
    for (i, (inst, p)) in instances.iter().zip(probs).enumerate() {
        let left_out = absent.iter().find(|(a, _)| *a == i).map(|(_, m)| m);
        let mut remaining = 1.0;
        for &(index, m) in &inst.members {
            let q = match left_out {
                Some(out) if out.contains(&m) => 0.0,
                _ => p[index as usize],
            };
            // A head that takes all that is left (to rounding) takes exactly all of it: an
            // AD normalised to 1 leaves no "none" world, so an example that needs one is
            // impossible, as ProbLog finds it.
            let w = if remaining <= 1e-15 {
                0.0
            } else if q / remaining > 1.0 - 1e-12 {
                1.0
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
pub(super) fn floor(p: f64) -> f64 {
    if p < 1e-6 {
        0.0
    } else {
        p
    }
}

/// Expected counts per parameter: `(tunable, key) → (Σ m·P(head ∧ body | e), Σ m·P(body | e))`.
pub(super) type Counts = Vec<((usize, String), (f64, f64))>;

/// The E step over all examples, in order of first appearance of each parameter; also the
/// log-likelihood and the (distinct) examples whose evidence is impossible, which it skips.
pub(super) fn expected_counts(
    plans: &[(ExamplePlan, f64)],
    values: &[f64],
    own_values: &[Option<Vec<f64>>],
    instances: &[Instance],
    keys: &[String],
    probs: &[Vec<f64>],
) -> (Counts, f64, Vec<usize>) {
    let mut counts: Counts = Vec::new();
    let mut slot: FxHashMap<(usize, String), usize> = FxHashMap::default();
    let (mut log_likelihood, mut ignored) = (0.0, Vec::new());
    for (i, ((plan, m), own)) in plans.iter().zip(own_values).enumerate() {
        let values = own.as_deref().unwrap_or(values);
        let z = values[plan.evidence];
        if z == f64::NEG_INFINITY {
            ignored.push(i);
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
