//! Answers past the exact wall: the loaded program + budgets → exact probabilities when the
//! compilation finishes within its share of the time, anytime bounds
//! ([`crate::bounds`]) in the time left when it does not.

use super::{Answers, RunOptions, Session};
use crate::bounds::{self, Bounds, BoundsOptions, QueryBounds};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::GroundProgram;
use crate::ground::GroundTask;
use std::time::Instant;

/// What a bounded run gave.
#[derive(Clone, Debug)]
pub enum Outcome {
    /// The compilation finished: exact probabilities.
    Exact(Answers),
    /// It did not (`why` says which budget ran out); the bounds found in the time left.
    Bounds {
        bounds: Bounds,
        output: String,
        why: Vec<Diagnostic>,
    },
}

impl Outcome {
    /// Every query's bounds (exact answers as equal bounds).
    pub fn bounds(&self) -> Vec<QueryBounds> {
        match self {
            Outcome::Exact(a) => a
                .results
                .iter()
                .map(|r| QueryBounds {
                    term: r.term.clone(),
                    lower: r.probability,
                    upper: r.probability,
                })
                .collect(),
            Outcome::Bounds { bounds, .. } => bounds.results.clone(),
        }
    }

    /// Whether the compilation finished (the bounds are the exact values).
    pub fn is_exact(&self) -> bool {
        matches!(self, Outcome::Exact(_))
    }

    /// What grounding printed.
    pub fn output(&self) -> &str {
        match self {
            Outcome::Exact(a) => &a.output,
            Outcome::Bounds { output, .. } => output,
        }
    }
}

impl Session {
    /// Anytime bounds of every query, without trying exact compilation first.
    pub fn bounds(
        &mut self,
        options: &RunOptions,
        search: &BoundsOptions,
    ) -> Result<(Bounds, String), Vec<Diagnostic>> {
        let mut options = options.clone();
        options.ground.task = GroundTask::Marginals;
        let (gp, output) = self.ground(&options)?;
        Ok((self.search_bounds(&gp, search, &options)?, output))
    }

    /// The bounds search under the run's deadline, interrupt flag and memory budget (where
    /// `search` names none), timed as the `bounds` stage.
    fn search_bounds(
        &mut self,
        gp: &GroundProgram,
        search: &BoundsOptions,
        options: &RunOptions,
    ) -> Result<Bounds, Vec<Diagnostic>> {
        let mut search = search.clone();
        search.deadline = search.deadline.or(options.compile.deadline);
        if search.interrupt.is_none() {
            search.interrupt = options.compile.interrupt.clone();
        }
        search.max_bytes = search.max_bytes.min(options.compile.max_bytes);
        let start = Instant::now();
        let result = bounds::bounds(gp, &search);
        self.timings.stages.push(("bounds", start.elapsed()));
        result
    }

    /// Exact probabilities if the compilation finishes within `exact_share` of the time budget
    /// (and the node and memory budgets); otherwise the bounds reached in the rest of it. A
    /// compilation stopped by the interrupt flag, and every error that is not a budget's, is
    /// the run's error.
    pub fn probabilities_or_bounds(
        &mut self,
        options: &RunOptions,
        search: &BoundsOptions,
        exact_share: f64,
    ) -> Result<Outcome, Vec<Diagnostic>> {
        let (gp, output) = self.ground(options)?;
        let mut exact = options.clone();
        if let Some(deadline) = options.compile.deadline {
            let now = Instant::now();
            let left = deadline.saturating_duration_since(now);
            exact.compile.deadline = Some(now + left.mul_f64(exact_share.clamp(0.0, 1.0)));
        }
        let why = match self.exact_answers(&gp, output.clone(), &exact) {
            Ok(answers) => return Ok(Outcome::Exact(answers)),
            Err(d) if is_budget(&d) => d,
            Err(d) => return Err(d),
        };
        Ok(Outcome::Bounds {
            bounds: self.search_bounds(&gp, search, options)?,
            output,
            why,
        })
    }
}

/// A compilation that ran out of its time, node or memory budget (not one interrupted).
pub fn is_budget(diags: &[Diagnostic]) -> bool {
    diags.first().is_some_and(|d| {
        d.class == ErrorClass::CompilationLimit && d.code != "tablog::circuit::interrupted"
    })
}
