//! Forward sampling: ground program + number of samples + seed → sampled possible worlds
//! restricted to the queries, and the estimated query probabilities.
//!
//! One sample draws every relevant choice group (one of its heads, or none, by the heads'
//! probabilities), then evaluates the ground program bottom-up in dependency order: an atom
//! is the OR of its bodies; a positive cycle is iterated from false to its least fixpoint, so a
//! sample is exactly a possible world's least model. Evidence is handled by **rejection**: a
//! world that contradicts an evidence atom is drawn again, so the accepted worlds follow
//! `P(w | e)`. The stream is Python's Mersenne Twister ([`crate::pyrandom`]) from the seed,
//! drawn in group order, so a seed gives the same samples on every run and platform (not
//! ProbLog's samples: `problog sample` draws lazily while grounding).
//!
//! No circuit is compiled: sampling scales with the ground program, also where exact
//! compilation does not.

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::{GroundProgram, GroupKind, Lit, NodeId, NodeKind};
use crate::pyrandom::PyRandom;
use crate::term::Answer;
use crate::term::Term;

#[derive(Clone, Debug)]
pub struct SampleOptions {
    /// Number of accepted samples.
    pub samples: usize,
    pub seed: u64,
    /// Keep every accepted world (for printing them), not only the counts.
    pub keep_worlds: bool,
    /// Give up after this many rejected worlds in a row per accepted one (improbable evidence).
    pub max_rejections: usize,
    /// Stop with an error past this instant (the run's `--timeout`), checked every 1024 draws.
    pub deadline: Option<std::time::Instant>,
    /// Stop with an error when raised (Ctrl-C, a caller's Stop), checked as often.
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
}

impl Default for SampleOptions {
    fn default() -> Self {
        SampleOptions {
            samples: 1000,
            seed: 0,
            keep_worlds: false,
            max_rejections: 100_000,
            deadline: None,
            interrupt: None,
        }
    }
}

/// One accepted world.
#[derive(Clone, Debug)]
pub struct World {
    /// The value of each query (in [`Samples::queries`] order).
    pub queries: Vec<bool>,
    /// The value of each relevant choice (in [`Samples::choices`] order).
    pub choices: Vec<bool>,
    /// The probability of the drawn choices (the world's prior probability).
    pub probability: f64,
}

#[derive(Clone, Debug, Default)]
pub struct Samples {
    /// The queries, in query order, duplicates removed.
    pub queries: Vec<Term>,
    /// The relevant choice nodes, in node order.
    pub choices: Vec<NodeId>,
    /// The accepted worlds, if kept.
    pub worlds: Vec<World>,
    /// In how many accepted worlds each query is true.
    pub counts: Vec<usize>,
    pub accepted: usize,
    pub rejected: usize,
}

impl Samples {
    /// The estimated `P(q | e)` of every query, sorted by name.
    pub fn estimates(&self) -> Vec<Answer> {
        let mut out: Vec<(String, Answer)> = self
            .queries
            .iter()
            .zip(&self.counts)
            .map(|(q, &c)| {
                let probability = c as f64 / self.accepted.max(1) as f64;
                let answer = Answer {
                    term: q.clone(),
                    probability,
                };
                (q.to_string(), answer)
            })
            .collect();
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out.into_iter().map(|(_, a)| a).collect()
    }
}

/// Draws `options.samples` worlds consistent with the evidence.
pub fn sample(gp: &GroundProgram, options: &SampleOptions) -> Result<Samples, Vec<Diagnostic>> {
    let relevant = gp.relevant_nodes();
    let choices: Vec<NodeId> = relevant
        .iter()
        .copied()
        .filter(|&n| matches!(gp.node(n).kind, NodeKind::Choice { .. }))
        .collect();
    let mut groups: Vec<u32> = choices.iter().map(|&n| group_of(gp, n)).collect();
    groups.sort_unstable();
    groups.dedup();
    check_groups(gp, &groups)?;
    let components = gp.all_components();
    check_cycles(gp, &components)?;
    let mut queries: Vec<(Term, Option<Lit>)> = Vec::new();
    for q in &gp.queries {
        if !queries.iter().any(|(n, _)| *n == q.term) {
            queries.push((q.term.clone(), q.lit));
        }
    }
    let mut out = Samples {
        queries: queries.iter().map(|(n, _)| n.clone()).collect(),
        choices: choices.clone(),
        counts: vec![0; queries.len()],
        ..Samples::default()
    };
    let mut rng = PyRandom::new(options.seed);
    let mut value = vec![false; gp.nodes.len()];
    let mut chosen = vec![u32::MAX; gp.groups.len()];
    let holds = |value: &[bool], l: Option<Lit>| {
        l.is_some_and(|l| value[l.node().0 as usize] != l.is_neg())
    };
    let mut rejected_in_a_row = 0;
    let mut draws = 0u64;
    while out.accepted < options.samples {
        draws += 1;
        if draws.is_multiple_of(1024) {
            let interrupted = options
                .interrupt
                .as_ref()
                .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed));
            let late = options
                .deadline
                .is_some_and(|d| std::time::Instant::now() > d);
            if interrupted || late {
                let (code, why) = if interrupted {
                    ("tablog::sample::interrupted", "was interrupted")
                } else {
                    (
                        "tablog::sample::time_budget",
                        "ran out of time (`--timeout`)",
                    )
                };
                let d = crate::diagnostics::Diagnostic::new(
                    crate::diagnostics::ErrorClass::GroundingLimit,
                    code,
                    format!(
                        "sampling {why} after {} of {} samples ({} rejected)",
                        out.accepted, options.samples, out.rejected
                    ),
                );
                return Err(vec![if late && !interrupted {
                    d.help("ask for fewer samples (`-N`) or raise `--timeout`")
                } else {
                    d
                }]);
            }
        }
        let probability = draw(gp, &groups, &mut rng, &mut chosen);
        for &n in &choices {
            let NodeKind::Choice { group, index, .. } = gp.node(n).kind else {
                continue;
            };
            value[n.0 as usize] = chosen[group as usize] == index;
        }
        for scc in &components {
            evaluate_component(gp, scc, &mut value);
        }
        if !gp.evidence.iter().all(|(t, v)| holds(&value, t.lit) == *v) {
            out.rejected += 1;
            rejected_in_a_row += 1;
            if rejected_in_a_row > options.max_rejections {
                return Err(vec![improbable_evidence(gp, out.rejected, out.accepted)]);
            }
            continue;
        }
        rejected_in_a_row = 0;
        out.accepted += 1;
        let world: Vec<bool> = queries.iter().map(|(_, l)| holds(&value, *l)).collect();
        for (c, &v) in out.counts.iter_mut().zip(&world) {
            *c += usize::from(v);
        }
        if options.keep_worlds {
            let choice_values = choices.iter().map(|n| value[n.0 as usize]).collect();
            out.worlds.push(World {
                queries: world,
                choices: choice_values,
                probability,
            });
        }
    }
    Ok(out)
}

fn group_of(gp: &GroundProgram, n: NodeId) -> u32 {
    match gp.node(n).kind {
        NodeKind::Choice { group, .. } => group,
        _ => unreachable!("only choice nodes have groups"),
    }
}

/// Draws a head (or none: `u32::MAX`) for every group; returns the product of their
/// probabilities. Heads not in the ground program count as none.
fn draw(gp: &GroundProgram, groups: &[u32], rng: &mut PyRandom, chosen: &mut [u32]) -> f64 {
    let mut probability = 1.0;
    for &g in groups {
        let group = &gp.groups[g as usize];
        let u = rng.random();
        let mut acc = 0.0;
        chosen[g as usize] = u32::MAX;
        for &(index, _) in &group.members {
            let p = group.probs[index as usize];
            acc += p;
            if u < acc {
                chosen[g as usize] = index;
                probability *= p;
                break;
            }
        }
        if chosen[g as usize] == u32::MAX {
            probability *= (1.0 - acc).max(0.0);
        }
    }
    probability
}

/// Evaluates one strongly connected component of derived nodes (its dependencies are done).
fn evaluate_component(gp: &GroundProgram, scc: &[NodeId], value: &mut [bool]) {
    let body_holds = |value: &[bool], b: u32| {
        gp.bodies[b as usize]
            .iter()
            .all(|l| value[l.node().0 as usize] != l.is_neg())
    };
    for &n in scc {
        value[n.0 as usize] = false;
    }
    loop {
        let mut changed = false;
        for &n in scc {
            if !value[n.0 as usize] && gp.node(n).bodies.iter().any(|&b| body_holds(value, b)) {
                value[n.0 as usize] = true;
                changed = true;
            }
        }
        if !changed || !gp.is_cyclic(scc) {
            return;
        }
    }
}

/// Decisions and learnable parameters without a start value cannot be sampled.
fn check_groups(gp: &GroundProgram, groups: &[u32]) -> Result<(), Vec<Diagnostic>> {
    for &g in groups {
        let group = &gp.groups[g as usize];
        let Some(&(_, node)) = group.members.first() else {
            continue;
        };
        let (message, help) = match group.kind {
            GroupKind::Decision => (
                format!(
                    "`{}` is a decision: sampling needs a strategy",
                    gp.node_name(node)
                ),
                "run `tablog dt FILE` to find the best strategy",
            ),
            _ if group
                .members
                .iter()
                .any(|&(i, _)| group.probs.get(i as usize).is_none_or(|p| p.is_nan())) =>
            {
                (
                    format!(
                        "the learnable parameter of `{}` has no start value",
                        gp.node_name(node)
                    ),
                    "give a start value `t(0.5)::...`, or learn it with `tablog lfi`",
                )
            }
            _ => continue,
        };
        return Err(vec![Diagnostic::new(
            ErrorClass::InvalidValue,
            "tablog::sample::no_weight",
            message,
        )
        .help(help)]);
    }
    Ok(())
}

/// A negation inside a cycle has no least model (the compiler reports the same).
fn check_cycles(gp: &GroundProgram, components: &[Vec<NodeId>]) -> Result<(), Vec<Diagnostic>> {
    for scc in components {
        if let Some(d) = gp.negative_cycle(scc, "tablog::sample::negative_cycle") {
            return Err(vec![d]);
        }
    }
    Ok(())
}

fn improbable_evidence(gp: &GroundProgram, rejected: usize, accepted: usize) -> Diagnostic {
    let mut d = Diagnostic::new(
        ErrorClass::InconsistentEvidenceError,
        "tablog::sample::improbable_evidence",
        format!("the evidence rejected {rejected} sampled worlds ({accepted} accepted): it is impossible or too improbable for rejection sampling"),
    )
    .help("`tablog prob FILE` computes the exact conditional probabilities");
    if let Some((t, _)) = gp.evidence.first() {
        d = d.at(t.span, "evidence");
    }
    d
}
