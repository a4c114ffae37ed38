//! Anytime bounds: ground program + a deadline → a lower and an upper bound on every query's
//! probability given the evidence, which tighten while time remains and meet when the
//! search has split the worlds finely enough to decide every query.
//!
//! Each query has its own search ([`search`]) over the cone of the query and the evidence
//! ([`interval`]): bounds on `P(q ∧ e)` and `P(¬q ∧ e)`, from which
//! `P(q | e) ∈ [L(q∧e) / (L(q∧e) + U(¬q∧e)), U(q∧e) / (U(q∧e) + L(¬q∧e))]`. The searches take
//! turns: the query whose interval is widest is split next. No circuit is compiled, so the
//! bounds exist where exact compilation runs out (`tablog prob --bounds`, and `tablog prob`
//! when its budget is spent).

mod interval;
mod search;
mod window;

use crate::diagnostics::Diagnostic;
use crate::evaluate::inconsistent_evidence;
use crate::ground::ground_program::{GroundProgram, Lit};
use crate::term::Term;
use search::QuerySearch;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Called about twice a second while the bounds narrow (`-v`), and once at the end.
#[derive(Clone)]
pub struct BoundsHook(pub Arc<dyn Fn(&BoundsProgress) + Send + Sync>);

impl std::fmt::Debug for BoundsHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("BoundsHook")
    }
}

#[derive(Clone, Debug)]
pub struct BoundsProgress {
    pub elapsed: Duration,
    /// Parts of the worlds split so far, over all queries.
    pub expanded: u64,
    /// Parts still open.
    pub open: usize,
    /// The widest interval now, and its query.
    pub widest: f64,
    pub widest_query: String,
    pub finished: bool,
}

#[derive(Clone, Debug)]
pub struct BoundsOptions {
    /// Stop here (the run's `--timeout`).
    pub deadline: Option<Instant>,
    /// Stop when raised (Ctrl-C): the bounds so far are the answer.
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Stop once every interval is at most this wide.
    pub gap: f64,
    /// Bytes the searches may hold (`--max-memory`).
    pub max_bytes: usize,
    /// Stop after splitting this many parts (tests look at the bounds part way).
    pub max_expansions: u64,
    /// Search at most this many seconds from its start (before the deadline if that is
    /// later): `tablog prob`'s fallback when the exact budget runs out early.
    pub max_seconds: Option<f64>,
    pub progress: Option<BoundsHook>,
}

impl Default for BoundsOptions {
    fn default() -> Self {
        BoundsOptions {
            deadline: None,
            interrupt: None,
            gap: 0.0,
            max_bytes: usize::MAX,
            max_expansions: u64::MAX,
            max_seconds: None,
            progress: None,
        }
    }
}

/// One query's bounds.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryBounds {
    pub term: Term,
    pub lower: f64,
    pub upper: f64,
}

impl QueryBounds {
    pub fn name(&self) -> String {
        self.term.to_string()
    }

    /// Whether the bounds have met (up to rounding).
    pub fn is_exact(&self) -> bool {
        self.upper - self.lower <= 1e-12
    }
}

/// Why the search stopped before every query was exact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stopped {
    /// Every interval is within the requested gap.
    Gap,
    Time,
    Interrupted,
    Memory,
    /// [`BoundsOptions::max_expansions`] parts were split.
    Expansions,
}

#[derive(Clone, Debug)]
pub struct Bounds {
    /// Sorted by name, duplicates removed (as [`crate::session::Answers`]).
    pub results: Vec<QueryBounds>,
    pub expanded: u64,
    pub open: usize,
    /// `None`: every query is exact.
    pub stopped: Option<Stopped>,
}

/// Bounds on every query of `gp` given its evidence.
pub fn bounds(gp: &GroundProgram, options: &BoundsOptions) -> Result<Bounds, Vec<Diagnostic>> {
    let start = Instant::now();
    let components = gp.all_components();
    gp.check_worlds(
        &gp.relevant_choices().1,
        &components,
        "bounds need",
        (
            "tablog::bounds::no_weight",
            "tablog::bounds::negative_cycle",
        ),
    )?;
    let own_deadline = options
        .max_seconds
        .and_then(|s| start.checked_add(Duration::from_secs_f64(s.clamp(0.0, 1e9))));
    let deadline = match (options.deadline, own_deadline) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    let mut evidence = Vec::new();
    for (t, value) in &gp.evidence {
        match (t.lit, value) {
            (Some(l), true) => evidence.push(l),
            (Some(l), false) => evidence.push(l.negate()),
            (None, false) => {}
            (None, true) => return Err(vec![inconsistent_evidence(gp)]),
        }
    }
    let mut names: Vec<(String, usize)> = gp
        .queries
        .iter()
        .enumerate()
        .map(|(i, q)| (q.name(), i))
        .collect();
    names.sort();
    names.dedup_by(|a, b| a.0 == b.0);
    let mut searches: Vec<QuerySearch> = names
        .iter()
        .map(|&(_, i)| {
            let query = gp.queries[i].lit;
            let roots: Vec<Lit> = query.iter().chain(&evidence).copied().collect();
            let cone = interval::Cone::new(gp, &roots, &components);
            QuerySearch::new(gp, query, evidence.clone(), cone)
        })
        .collect();
    let windows = window_intervals(gp, &names, &evidence, deadline, options);
    let mut last_report = Instant::now();
    let width = |(s, w): (&QuerySearch, &Option<(f64, f64)>)| match within(s.joint(), *w) {
        Some((lo, hi)) if !s.is_finished() => hi - lo,
        _ => -1.0,
    };
    let stopped = loop {
        let widest = searches
            .iter()
            .zip(&windows)
            .enumerate()
            .map(|(i, s)| (width(s), i))
            .max_by(|a, b| a.0.total_cmp(&b.0));
        let Some((w, i)) = widest.filter(|&(w, _)| w >= 0.0) else {
            break None;
        };
        if w <= options.gap {
            break Some(Stopped::Gap);
        }
        if options
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
        {
            break Some(Stopped::Interrupted);
        }
        if deadline.is_some_and(|d| Instant::now() >= d) {
            break Some(Stopped::Time);
        }
        if searches.iter().map(QuerySearch::bytes).sum::<usize>() > options.max_bytes {
            break Some(Stopped::Memory);
        }
        let expanded: u64 = searches.iter().map(|s| s.expanded).sum();
        if expanded >= options.max_expansions {
            break Some(Stopped::Expansions);
        }
        let batch = (options.max_expansions - expanded).min(64) as usize;
        searches[i].expand(gp, batch);
        if let Some(hook) = &options.progress {
            if last_report.elapsed() >= Duration::from_millis(500) {
                last_report = Instant::now();
                (hook.0)(&progress(&searches, &windows, &names, start, false));
            }
        }
    };
    if let Some(hook) = &options.progress {
        (hook.0)(&progress(&searches, &windows, &names, start, true));
    }
    let mut results = Vec::with_capacity(searches.len());
    for ((s, w), (_, i)) in searches.iter().zip(&windows).zip(&names) {
        let Some((lower, upper)) = within(s.joint_exactly(), *w) else {
            return Err(vec![inconsistent_evidence(gp)]);
        };
        results.push(QueryBounds {
            term: gp.queries[*i].term.clone(),
            lower,
            upper,
        });
    }
    Ok(Bounds {
        results,
        expanded: searches.iter().map(|s| s.expanded).sum(),
        open: searches.iter().map(QuerySearch::open_parts).sum(),
        stopped,
    })
}

/// The search's interval on `P(q | e)` from its joint bounds, narrowed by the window's.
fn within(joint: search::Joint, window: Option<(f64, f64)>) -> Option<(f64, f64)> {
    let (lo, hi) = search::conditional(joint)?;
    Some(match window {
        Some((a, b)) => {
            let lo = lo.max(a);
            (lo, hi.min(b).max(lo))
        }
        None => (lo, hi),
    })
}

/// Ground programs with more nodes get no windows ([`window`]).
const WINDOW_PROGRAM_NODES: usize = 1 << 21;

/// Node budget of one query's window BDD ([`window`]).
const WINDOW_NODES: usize = 1 << 21;

/// Every query's window interval ([`window`]), which take at most half the time left
/// between them (in equal turns), before the search starts.
fn window_intervals(
    gp: &GroundProgram,
    names: &[(String, usize)],
    evidence: &[Lit],
    deadline: Option<Instant>,
    options: &BoundsOptions,
) -> Vec<Option<(f64, f64)>> {
    let mut out = Vec::with_capacity(names.len());
    // A program this large has no window worth its readers' map (a deterministic closure's
    // ten million nodes would take a gigabyte of it).
    if gp.nodes.len() > WINDOW_PROGRAM_NODES {
        out.resize(names.len(), None);
        return out;
    }
    let readers = window::Readers::new(gp);
    for (k, &(_, i)) in names.iter().enumerate() {
        let Some(query) = gp.queries[i].lit else {
            out.push(None);
            continue;
        };
        let now = Instant::now();
        let share =
            |d: Instant| now + d.saturating_duration_since(now) / (2 * (names.len() - k)) as u32;
        let budget = window::WindowBudget {
            deadline: deadline.map(share),
            interrupt: options.interrupt.clone(),
            max_nodes: WINDOW_NODES.min(options.max_bytes / 64).max(1 << 10),
            gap: options.gap,
        };
        out.push(window::window_bounds(
            gp, &readers, query, evidence, &budget,
        ));
    }
    out
}

fn progress(
    searches: &[QuerySearch],
    windows: &[Option<(f64, f64)>],
    names: &[(String, usize)],
    start: Instant,
    finished: bool,
) -> BoundsProgress {
    let mut widest = 0.0;
    let mut widest_query = String::new();
    for ((s, w), (name, _)) in searches.iter().zip(windows).zip(names) {
        if let Some((lo, hi)) = within(s.joint(), *w) {
            if hi - lo > widest {
                widest = hi - lo;
                widest_query.clone_from(name);
            }
        }
    }
    BoundsProgress {
        elapsed: start.elapsed(),
        expanded: searches.iter().map(|s| s.expanded).sum(),
        open: searches.iter().map(QuerySearch::open_parts).sum(),
        widest,
        widest_query,
        finished,
    }
}
