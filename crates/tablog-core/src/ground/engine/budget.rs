//! The grounding budgets: steps between checks, the time budget, the resident-memory budget
//! and the interrupt flag. Input: the work the search reports ([`Engine::charge`]). Output: a
//! `GroundingLimit` error naming the budget that ran out.

use super::{Engine, Halt, Res};
use crate::diagnostics::{Diagnostic, ErrorClass};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// How often, at most, the resident memory is read from the system.
const MEMORY_PERIOD: Duration = Duration::from_millis(5);

/// Limits that turn runaway grounding into a clear error.
#[derive(Clone, Debug)]
pub struct Budget {
    pub max_depth: u32,
    pub max_tables: usize,
    pub max_nodes: usize,
    pub max_seconds: f64,
    /// The most resident memory (bytes) the process may reach while grounding (`--max-memory`;
    /// read where the system tells it, on Linux).
    pub max_resident_bytes: usize,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            max_depth: 100_000,
            max_tables: 5_000_000,
            max_nodes: 20_000_000,
            max_seconds: 300.0,
            max_resident_bytes: usize::MAX,
        }
    }
}

impl Engine<'_> {
    /// Counts one step of the search and checks the budgets every few thousand steps.
    pub(super) fn tick(&mut self) -> Res {
        self.charge(1)
    }

    /// Counts `work` steps (a builtin's loop or a long term's encoding weighs more than one
    /// call) and checks the interrupt flag and the clock once about 4096 steps have passed
    /// since the last check, so a long builtin is stopped as promptly as a long search.
    #[inline]
    pub fn charge(&mut self, work: u64) -> Res {
        if self.heap.occurs_violation {
            return self.occurs_check();
        }
        self.steps += work;
        if self.steps >= self.next_check {
            return self.check_budgets();
        }
        Ok(())
    }

    /// Charges the heap cells allocated since `since`, one step per `cells_per_step` (a
    /// decoded answer or call, a copied term).
    pub fn charge_growth(&mut self, since: crate::ground::heap::Mark, cells_per_step: u64) -> Res {
        let grown = (self.heap.cells.len() as u64).saturating_sub(since.height() as u64);
        self.charge(grown / cells_per_step)
    }

    /// A budget ran out: the run's clause is to blame, not the goal that happened to be the
    /// last one dispatched.
    fn limit_error(&self, code: &'static str, message: String) -> Halt {
        let d = Diagnostic::new(ErrorClass::GroundingLimit, code, message)
            .at(self.clause_span(), "while grounding this clause");
        Halt::Error(Box::new(d))
    }

    /// The interrupt flag, the clock and the memory, once [`Engine::charge`] says it is time.
    #[cold]
    fn check_budgets(&mut self) -> Res {
        self.next_check = self.steps + 0x1000;
        if self.interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
            return Err(self.limit_error("tablog::ground::interrupted", "interrupted".into()));
        }
        let elapsed = self.started.elapsed().as_secs_f64();
        if elapsed > self.budget.max_seconds {
            return Err(self.limit_error(
                "tablog::ground::time_budget",
                format!(
                    "ground stage ran out of time: grounding took longer than the {} s budget (`--timeout`); ground program so far: {} atoms and choices, {} rules",
                    self.budget.max_seconds,
                    self.gp.nodes.len(),
                    self.gp.bodies.len()
                ),
            ));
        }
        self.check_memory()
    }

    /// The memory budget, read from the system at most every [`MEMORY_PERIOD`].
    fn check_memory(&mut self) -> Res {
        if self.budget.max_resident_bytes == usize::MAX
            || self.memory_checked.elapsed() < MEMORY_PERIOD
        {
            return Ok(());
        }
        self.memory_checked = Instant::now();
        let Some(resident) = resident_bytes() else {
            return Ok(());
        };
        if resident <= self.budget.max_resident_bytes {
            return Ok(());
        }
        Err(self.limit_error(
            "tablog::ground::memory_budget",
            format!(
                "ground stage ran out of memory: the process reached {} MiB, over the {} MiB budget (`--max-memory`); ground program so far: {} atoms and choices, {} rules, {} distinct calls",
                resident >> 20,
                self.budget.max_resident_bytes >> 20,
                self.gp.nodes.len(),
                self.gp.bodies.len(),
                self.tables.len()
            ),
        ))
    }
}

/// The process's resident memory in bytes (Linux: `VmRSS` of `/proc/self/status`; elsewhere
/// unknown, and the memory budget is then not checked while grounding).
pub fn resident_bytes() -> Option<usize> {
    status_bytes("VmRSS:")
}

/// The process's peak resident memory so far, where the system tells it (Linux).
pub fn peak_resident_bytes() -> Option<usize> {
    status_bytes("VmHWM:")
}

/// A memory line of `/proc/self/status`, in bytes.
fn status_bytes(field: &str) -> Option<usize> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with(field))?;
    let kib: usize = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}
