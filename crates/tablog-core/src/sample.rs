//! Sampling: ground program + number of samples + seed → sampled possible worlds restricted
//! to the queries, and the estimated query probabilities with their standard errors.
//!
//! One sample draws every relevant choice group (one of its heads, or none, by the heads'
//! probabilities), then evaluates the ground program bottom-up in dependency order: an atom
//! is the OR of its bodies; a positive cycle is iterated from false to its least fixpoint, so a
//! sample is exactly a possible world's least model. Evidence is handled by one of three
//! [`Method`]s:
//! - **rejection**: a world that contradicts an evidence atom is drawn again, so the accepted
//!   worlds follow `P(w | e)`;
//! - **likelihood weighting** ([`weighting`]): evidence on probabilistic facts fixes them, and
//!   evidence on an atom whose rules end in facts of their own (`fires :- fault, detects.
//!   fires :- noise.`) is not drawn but weighs the world by its likelihood given the rest;
//! - **Metropolis–Hastings** ([`chain`]): a Markov chain over the worlds that satisfy the
//!   evidence, for evidence too improbable for rejection (cplint's MCINTYRE is the model).
//!
//! The stream is Python's Mersenne Twister ([`crate::pyrandom`]) from the seed, drawn in group
//! order, so a seed gives the same samples on every run and platform (not ProbLog's samples:
//! `problog sample` draws lazily while grounding). Estimates come with a standard error and a
//! 95% Wilson interval over the effective number of samples (the accepted samples; Kish's
//! `(Σw)² / Σw²` for weighted ones; from batch means for a chain).
//!
//! No circuit is compiled: sampling scales with the ground program, also where exact
//! compilation does not.

mod chain;
mod weighting;

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::{GroundProgram, Lit, NodeId, NodeKind, NO_HEAD};
use crate::pyrandom::PyRandom;
use crate::term::Answer;
use crate::term::Term;

/// How the evidence is taken into account.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Method {
    #[default]
    Rejection,
    /// Likelihood weighting: weighted worlds (estimates only).
    Likelihood,
    /// Metropolis–Hastings: a chain of worlds that satisfy the evidence.
    MetropolisHastings,
}

impl Method {
    pub fn name(self) -> &'static str {
        match self {
            Method::Rejection => "rejection",
            Method::Likelihood => "likelihood weighting",
            Method::MetropolisHastings => "Metropolis-Hastings",
        }
    }
}

#[derive(Clone, Debug)]
pub struct SampleOptions {
    /// Number of accepted samples.
    pub samples: usize,
    pub seed: u64,
    pub method: Method,
    /// Keep every accepted world (for printing them), not only the counts.
    pub keep_worlds: bool,
    /// Give up after this many rejected worlds in a row per accepted one (improbable evidence;
    /// for a chain, the draws spent looking for a first world with the evidence).
    pub max_rejections: usize,
    /// Steps of a Metropolis–Hastings chain before its first sample.
    pub burn_in: usize,
    /// Stop with an error past this instant (the run's `--timeout`), checked every 1024 draws.
    pub deadline: Option<std::time::Instant>,
    /// Stop with an error when raised (Ctrl-C, a caller's Stop), checked as often.
    pub interrupt: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Told the number of accepted samples as often (a progress bar).
    pub progress: Option<Observer<usize>>,
}

/// A callback that watches a long run (the samples accepted, an EM iteration); it must be
/// cheap and may be called from any thread.
#[derive(Clone)]
pub struct Observer<T>(pub std::sync::Arc<dyn Fn(T) + Send + Sync>);

impl<T> std::fmt::Debug for Observer<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Observer")
    }
}

impl Default for SampleOptions {
    fn default() -> Self {
        SampleOptions {
            samples: 1000,
            seed: 0,
            method: Method::Rejection,
            keep_worlds: false,
            max_rejections: 100_000,
            burn_in: 1000,
            deadline: None,
            interrupt: None,
            progress: None,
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
    pub method: Method,
    /// The queries, in query order, duplicates removed.
    pub queries: Vec<Term>,
    /// The relevant choice nodes, in node order.
    pub choices: Vec<NodeId>,
    /// The accepted worlds, if kept.
    pub worlds: Vec<World>,
    /// In how many accepted worlds each query is true (for weighted worlds: their weight).
    pub counts: Vec<f64>,
    /// Per query, the sum of the squared weights of the worlds where it is true.
    pub squares: Vec<f64>,
    /// The accepted worlds' total weight and total squared weight (their number, unweighted).
    pub weight: f64,
    pub weight_squares: f64,
    /// For a chain: per query, the number of samples where it holds in each batch of
    /// [`Samples::batch`] consecutive samples.
    pub batches: Vec<Vec<u32>>,
    pub batch: usize,
    pub accepted: usize,
    /// Worlds drawn and refused by the evidence (for a chain: proposals refused).
    pub rejected: usize,
}

/// An estimate of `P(q | e)` with its uncertainty.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    pub answer: Answer,
    pub std_error: f64,
    /// The 95% Wilson interval over the effective number of samples.
    pub interval: (f64, f64),
    pub effective_samples: f64,
}

impl Samples {
    /// The estimated `P(q | e)` of every query, sorted by name.
    pub fn estimates(&self) -> Vec<Answer> {
        self.estimates_with_errors()
            .into_iter()
            .map(|e| e.answer)
            .collect()
    }

    /// [`Samples::estimates`] with standard errors and intervals.
    pub fn estimates_with_errors(&self) -> Vec<Estimate> {
        let mut out: Vec<(String, Estimate)> = self
            .queries
            .iter()
            .enumerate()
            .map(|(i, q)| {
                let e = self.estimate(i, q);
                (q.to_string(), e)
            })
            .collect();
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out.into_iter().map(|(_, e)| e).collect()
    }

    fn estimate(&self, i: usize, q: &Term) -> Estimate {
        let total = self.weight.max(f64::MIN_POSITIVE);
        let p = (self.counts[i] / total).clamp(0.0, 1.0);
        let samples = self.accepted as f64;
        let effective = match self.method {
            Method::Rejection => samples,
            Method::Likelihood => {
                // The delta method's variance of a ratio estimator, as an effective size.
                let variance = (self.squares[i] * (1.0 - 2.0 * p) + p * p * self.weight_squares)
                    / (total * total);
                effective_size(p, variance, samples)
                    .min(self.weight * self.weight / self.weight_squares.max(f64::MIN_POSITIVE))
            }
            Method::MetropolisHastings => {
                let means: Vec<f64> = self.batches[i]
                    .iter()
                    .map(|&c| c as f64 / self.batch.max(1) as f64)
                    .collect();
                if means.len() < 2 {
                    samples
                } else {
                    let b = means.len() as f64;
                    let mean = means.iter().sum::<f64>() / b;
                    let var = means.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / (b - 1.0);
                    effective_size(p, var / b, samples)
                }
            }
        };
        let effective = effective.max(1.0);
        Estimate {
            answer: Answer {
                term: q.clone(),
                probability: p,
            },
            std_error: (p * (1.0 - p) / effective).sqrt(),
            interval: wilson(p, effective),
            effective_samples: effective,
        }
    }
}

/// The number of independent samples that would give an estimate of `p` this variance (at
/// most `samples`; all of them when the variance is 0).
fn effective_size(p: f64, variance: f64, samples: f64) -> f64 {
    if variance <= 0.0 || p <= 0.0 || p >= 1.0 {
        samples
    } else {
        (p * (1.0 - p) / variance).min(samples)
    }
}

/// The 95% Wilson score interval of a proportion `p` over `n` samples.
fn wilson(p: f64, n: f64) -> (f64, f64) {
    let z = 1.959_963_984_540_054_f64;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// The part of a ground program a sampler reads, and one world's values.
struct Worlds<'a> {
    gp: &'a GroundProgram,
    /// The relevant choice groups, ascending.
    groups: Vec<u32>,
    /// The relevant choice nodes, ascending.
    choices: Vec<NodeId>,
    components: Vec<Vec<NodeId>>,
    /// The queries, duplicates removed.
    queries: Vec<(Term, Option<Lit>)>,
    /// Per node: its value in the current world.
    value: Vec<bool>,
    /// Per group: the head drawn ([`NO_HEAD`] for none).
    chosen: Vec<u32>,
    draws: u64,
}

impl<'a> Worlds<'a> {
    fn new(gp: &'a GroundProgram) -> Result<Worlds<'a>, Vec<Diagnostic>> {
        let (choices, groups) = gp.relevant_choices();
        let components = gp.all_components();
        gp.check_worlds(
            &groups,
            &components,
            "sampling needs",
            (
                "tablog::sample::no_weight",
                "tablog::sample::negative_cycle",
            ),
        )?;
        let mut queries: Vec<(Term, Option<Lit>)> = Vec::new();
        for q in &gp.queries {
            if !queries.iter().any(|(n, _)| *n == q.term) {
                queries.push((q.term.clone(), q.lit));
            }
        }
        Ok(Worlds {
            gp,
            groups,
            choices,
            components,
            queries,
            value: vec![false; gp.nodes.len()],
            chosen: vec![NO_HEAD; gp.groups.len()],
            draws: 0,
        })
    }

    fn holds(&self, l: Option<Lit>) -> bool {
        l.is_some_and(|l| self.value[l.node().0 as usize] != l.is_neg())
    }

    /// Sets the choice nodes from `chosen` and evaluates every component.
    fn evaluate(&mut self) {
        self.draws += 1;
        for &n in &self.choices {
            let NodeKind::Choice { group, index, .. } = self.gp.node(n).kind else {
                continue;
            };
            self.value[n.0 as usize] = self.chosen[group as usize] == index;
        }
        for scc in &self.components {
            evaluate_component(self.gp, scc, &mut self.value);
        }
    }

    /// How many evidence atoms the current world contradicts.
    fn violations(&self) -> usize {
        self.gp
            .evidence
            .iter()
            .filter(|(t, v)| self.holds(t.lit) != *v)
            .count()
    }

    fn query_values(&self) -> Vec<bool> {
        self.queries.iter().map(|(_, l)| self.holds(*l)).collect()
    }

    fn world(&self, probability: f64) -> World {
        World {
            queries: self.query_values(),
            choices: self
                .choices
                .iter()
                .map(|n| self.value[n.0 as usize])
                .collect(),
            probability,
        }
    }

    /// The prior probability of the current choices.
    fn prior(&self) -> f64 {
        self.groups
            .iter()
            .map(|&g| self.gp.groups[g as usize].outcome_probability(self.chosen[g as usize]))
            .product()
    }

    fn samples(&self, method: Method) -> Samples {
        Samples {
            method,
            queries: self.queries.iter().map(|(n, _)| n.clone()).collect(),
            choices: self.choices.clone(),
            counts: vec![0.0; self.queries.len()],
            squares: vec![0.0; self.queries.len()],
            ..Samples::default()
        }
    }

    /// The run's error once its deadline has passed or its interrupt flag is up (checked
    /// every 1024 draws).
    fn check_budget(&self, options: &SampleOptions, out: &Samples) -> Result<(), Vec<Diagnostic>> {
        if !self.draws.is_multiple_of(1024) {
            return Ok(());
        }
        if let Some(progress) = &options.progress {
            (progress.0)(out.accepted);
        }
        let interrupted = options
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed));
        let late = options
            .deadline
            .is_some_and(|d| std::time::Instant::now() > d);
        if !interrupted && !late {
            return Ok(());
        }
        let (code, why) = if interrupted {
            ("tablog::sample::interrupted", "was interrupted")
        } else {
            (
                "tablog::sample::time_budget",
                "ran out of time (`--timeout`)",
            )
        };
        let d = Diagnostic::new(
            ErrorClass::GroundingLimit,
            code,
            format!(
                "sampling {why} after {} of {} samples ({} rejected)",
                out.accepted, options.samples, out.rejected
            ),
        );
        Err(vec![if late && !interrupted {
            d.help("ask for fewer samples (`-N`) or raise `--timeout`")
        } else {
            d
        }])
    }
}

/// Draws `options.samples` worlds and estimates the queries given the evidence.
pub fn sample(gp: &GroundProgram, options: &SampleOptions) -> Result<Samples, Vec<Diagnostic>> {
    let mut worlds = Worlds::new(gp)?;
    match options.method {
        Method::Rejection => rejection(&mut worlds, options),
        Method::Likelihood => weighting::sample(&mut worlds, options),
        Method::MetropolisHastings => chain::sample(&mut worlds, options),
    }
}

fn rejection(worlds: &mut Worlds, options: &SampleOptions) -> Result<Samples, Vec<Diagnostic>> {
    let gp = worlds.gp;
    let mut out = worlds.samples(Method::Rejection);
    let mut rng = PyRandom::new(options.seed);
    let mut rejected_in_a_row = 0;
    while out.accepted < options.samples {
        worlds.check_budget(options, &out)?;
        let probability = draw(gp, &worlds.groups, &mut rng, &mut worlds.chosen);
        worlds.evaluate();
        if worlds.violations() > 0 {
            reject(gp, &mut out, &mut rejected_in_a_row, options)?;
            continue;
        }
        rejected_in_a_row = 0;
        record(&mut out, &worlds.query_values(), 1.0);
        if options.keep_worlds {
            out.worlds.push(worlds.world(probability));
        }
    }
    Ok(out)
}

/// Counts a world the evidence refused; the error once too many came in a row.
fn reject(
    gp: &GroundProgram,
    out: &mut Samples,
    in_a_row: &mut usize,
    options: &SampleOptions,
) -> Result<(), Vec<Diagnostic>> {
    out.rejected += 1;
    *in_a_row += 1;
    if *in_a_row > options.max_rejections {
        return Err(vec![improbable_evidence(gp, out.rejected, out.accepted)]);
    }
    Ok(())
}

/// Counts one accepted world of weight `w`.
fn record(out: &mut Samples, queries: &[bool], w: f64) {
    out.accepted += 1;
    out.weight += w;
    out.weight_squares += w * w;
    for (i, &v) in queries.iter().enumerate() {
        if v {
            out.counts[i] += w;
            out.squares[i] += w * w;
        }
    }
}

/// Draws a head (or none: [`NO_HEAD`]) for every group; returns the product of their
/// probabilities. Heads not in the ground program count as none.
fn draw(gp: &GroundProgram, groups: &[u32], rng: &mut PyRandom, chosen: &mut [u32]) -> f64 {
    let mut probability = 1.0;
    for &g in groups {
        let (head, p) = gp.groups[g as usize].pick(rng.random());
        chosen[g as usize] = head;
        probability *= p;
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
