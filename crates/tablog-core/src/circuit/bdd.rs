//! A reduced ordered BDD package: hash-consed nodes in one arena, a unique table, a lossy
//! direct-mapped computed table (the apply cache) and fixed terminals. Node `i`'s children always have smaller indices, so an ascending sweep
//! is a topological order (the evaluator relies on this).

mod unique;

use crate::slots::Probe;
use unique::UniqueTable;

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

pub type BddRef = u32;
pub const FALSE: BddRef = 0;
pub const TRUE: BddRef = 1;
/// Level of the terminals: below every variable.
pub const TERMINAL: u32 = u32::MAX;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BddNode {
    pub level: u32,
    pub lo: BddRef,
    pub hi: BddRef,
}

/// Why a BDD operation stopped: which budget ran out, or another thread cancelled it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exhausted {
    Nodes,
    Time,
    Memory,
    Cancelled,
    /// The run's interrupt flag was raised (Ctrl-C, a Stop button).
    Interrupted,
}

/// Budgets shared by every manager of one compilation (the portfolio's members): a node count
/// per manager, a deadline, and a memory budget for all of them together, so that two members
/// never both grow to the limit — the one that crosses it stops and frees its memory.
#[derive(Debug, Default)]
pub struct Limits<'g> {
    pub deadline: Option<Instant>,
    pub max_bytes: usize,
    /// Set to stop every manager (reported as [`Exhausted::Cancelled`]).
    pub cancel: AtomicBool,
    /// The run's interrupt flag, raised from outside (reported as [`Exhausted::Interrupted`]).
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Bytes reported by the managers so far.
    bytes: AtomicUsize,
    /// The largest node count any manager reached (for the budget message).
    pub peak_nodes: AtomicUsize,
    /// Told about each manager's progress about once a second (`-v`).
    pub progress: Option<ProgressHook>,
    /// Names an atom of the ground program, for the progress reports.
    pub atom_name: Option<AtomNamer<'g>>,
}

impl Limits<'_> {
    /// Whether every manager must stop now: interrupted, cancelled by a faster member, or
    /// past the deadline.
    fn stopped(&self) -> Result<(), Exhausted> {
        if self
            .interrupt
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
        {
            return Err(Exhausted::Interrupted);
        }
        if self.cancel.load(Ordering::Relaxed) {
            return Err(Exhausted::Cancelled);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err(Exhausted::Time);
        }
        Ok(())
    }

    pub fn new(deadline: Option<Instant>, max_bytes: usize) -> Limits<'static> {
        Limits {
            deadline,
            max_bytes,
            cancel: AtomicBool::new(false),
            interrupt: None,
            bytes: AtomicUsize::new(0),
            peak_nodes: AtomicUsize::new(0),
            progress: None,
            atom_name: None,
        }
    }
}

/// The name of a ground program's atom by its node index (the program outlives the budgets).
#[derive(Clone, Copy)]
pub struct AtomNamer<'g>(pub &'g (dyn Fn(u32) -> String + Sync));

impl std::fmt::Debug for AtomNamer<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("AtomNamer")
    }
}

/// Where one manager of a compilation stands (reported to a [`ProgressHook`]).
#[derive(Clone, Debug)]
pub struct Progress {
    /// Which portfolio member (the variable order's name).
    pub member: &'static str,
    /// Since the member started.
    pub elapsed: Duration,
    /// Strongly connected components of the ground program compiled so far, and in all.
    pub components_done: usize,
    pub components: usize,
    /// Nodes in the arena (live and dead).
    pub nodes: usize,
    /// Atoms of the component being compiled (the one that is slow when reports repeat it),
    /// and the name of one of them.
    pub component_atoms: usize,
    pub component_atom: Option<String>,
    /// The member has finished (its last report).
    pub finished: bool,
}

/// A callback for [`Progress`] reports; it must be cheap and may be called from any thread.
#[derive(Clone)]
pub struct ProgressHook(pub Arc<dyn Fn(&Progress) + Send + Sync>);

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook")
    }
}

/// A manager's own progress counters (see [`Bdd::report`]).
#[derive(Clone, Copy, Debug)]
pub struct Status {
    pub member: &'static str,
    pub started: Instant,
    pub components_done: usize,
    pub components: usize,
    /// Atoms of the component being compiled, and the node of its first atom.
    pub component_atoms: usize,
    pub component_first: Option<u32>,
    last_report: Instant,
}

impl Status {
    pub fn new(member: &'static str) -> Status {
        let now = Instant::now();
        Status {
            member,
            started: now,
            components_done: 0,
            components: 0,
            component_atoms: 0,
            component_first: None,
            last_report: now,
        }
    }
}

/// How often progress is reported.
const REPORT_EVERY: Duration = Duration::from_secs(1);

/// Nodes a manager has room for before its arena and unique table first grow.
const INITIAL_NODES: usize = 1 << 14;

/// How often (in new nodes) a manager checks the clock, the memory and the cancel flag.
const CHECK_EVERY: usize = 0xFFF;

/// Operation tags in the computed table.
const OP_AND: u32 = 0;
const OP_OR: u32 = 1;
const OP_NOT: u32 = 2;
/// `f ∨ (a ∧ b)`: the tag is `OP_OR_AND + f` (operands `a`, `b`), so a slot holds the triple.
const OP_OR_AND: u32 = 3;

/// One slot of the direct-mapped computed table (a lossy apply cache, as in CUDD): a collision
/// overwrites, which costs a recomputation but never a wrong answer.
#[derive(Clone, Copy)]
struct CacheEntry {
    a: BddRef,
    b: BddRef,
    op: u32,
    result: BddRef,
}

const EMPTY_ENTRY: CacheEntry = CacheEntry {
    a: u32::MAX,
    b: u32::MAX,
    op: u32::MAX,
    result: 0,
};

pub struct Bdd<'c> {
    pub nodes: Vec<BddNode>,
    unique: UniqueTable,
    cache: Vec<CacheEntry>,
    cache_mask: usize,
    pub max_nodes: usize,
    /// The shared budgets and cancel flag, if any.
    pub limits: Option<&'c Limits<'c>>,
    /// The bytes this manager has added to `limits`.
    reported: usize,
    /// Progress counters for `limits.progress`.
    pub status: Status,
    /// Apply calls since the last clock check (see [`STEPS_PER_CHECK`]).
    steps: u32,
    /// Apply calls since the computed table last grew (see `grow_cache_for_work`).
    steps_since_growth: usize,
}

/// Apply steps between two checks of the clock and the cancel flag, for operations that run
/// long on cached results without making nodes (the node-count check would not come).
const STEPS_PER_CHECK: u32 = 1 << 16;

impl<'c> Bdd<'c> {
    pub fn new(max_nodes: usize) -> Bdd<'c> {
        let t = BddNode {
            level: TERMINAL,
            lo: 0,
            hi: 0,
        };
        let u = BddNode {
            level: TERMINAL,
            lo: 1,
            hi: 1,
        };
        Bdd {
            nodes: {
                let mut nodes = Vec::with_capacity(INITIAL_NODES);
                nodes.extend([t, u]);
                nodes
            },
            // Presized: growing from empty rehashes a dozen times (7% of `bn_6`).
            unique: UniqueTable::with_capacity(INITIAL_NODES),
            cache: vec![EMPTY_ENTRY; 1 << 16],
            cache_mask: (1 << 16) - 1,
            max_nodes,
            limits: None,
            reported: 0,
            status: Status::new("bdd"),
            steps: 0,
            steps_since_growth: 0,
        }
    }

    /// Tells the progress hook where this manager stands: always when `finished`, otherwise
    /// at most once per second.
    pub fn report(&mut self, finished: bool) {
        let Some(limits) = self.limits else {
            return;
        };
        let Some(hook) = limits.progress.as_ref() else {
            return;
        };
        let now = Instant::now();
        if !finished && now.duration_since(self.status.last_report) < REPORT_EVERY {
            return;
        }
        self.status.last_report = now;
        let s = self.status;
        (hook.0)(&Progress {
            member: s.member,
            elapsed: now.duration_since(s.started),
            components_done: s.components_done,
            components: s.components,
            nodes: self.nodes.len(),
            component_atoms: s.component_atoms,
            component_atom: s
                .component_first
                .zip(limits.atom_name)
                .filter(|_| !finished)
                .map(|(n, name)| (name.0)(n)),
            finished,
        });
    }

    /// Approximate heap bytes: the node arena, the unique table and the computed table.
    pub fn bytes(&self) -> usize {
        self.nodes.capacity() * std::mem::size_of::<BddNode>()
            + self.unique.bytes()
            + self.cache.len() * std::mem::size_of::<CacheEntry>()
    }

    /// Checks the shared budgets (called every [`CHECK_EVERY`] new nodes).
    fn check(&mut self) -> Result<(), Exhausted> {
        let Some(limits) = self.limits else {
            return Ok(());
        };
        limits
            .peak_nodes
            .fetch_max(self.nodes.len(), Ordering::Relaxed);
        self.report(false);
        limits.stopped()?;
        let now = self.bytes();
        let total = if now >= self.reported {
            limits
                .bytes
                .fetch_add(now - self.reported, Ordering::Relaxed)
                + (now - self.reported)
        } else {
            limits
                .bytes
                .fetch_sub(self.reported - now, Ordering::Relaxed)
                - (self.reported - now)
        };
        self.reported = now;
        // Growing a table briefly holds the old and the new one, and the allocator returns
        // freed blocks to the system late: peak RSS measured at about twice this estimate.
        if total.saturating_mul(2) > limits.max_bytes {
            self.release();
            return Err(Exhausted::Memory);
        }
        Ok(())
    }

    /// The cancel flag and the deadline only (cheap enough for every [`STEPS_PER_CHECK`]
    /// apply steps).
    fn check_clock(&mut self) -> Result<(), Exhausted> {
        let Some(limits) = self.limits else {
            return Ok(());
        };
        if let Err(why) = limits.stopped() {
            self.release();
            return Err(why);
        }
        self.report(false);
        Ok(())
    }

    /// Withdraws this manager's bytes from the shared total (it is about to be dropped).
    pub fn release(&mut self) {
        if let Some(limits) = self.limits {
            limits.bytes.fetch_sub(self.reported, Ordering::Relaxed);
            self.reported = 0;
        }
    }

    fn slot(&self, op: u32, a: BddRef, b: BddRef) -> usize {
        let h = (a as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ (b as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
            ^ (op as u64).wrapping_mul(0x1656_67B1_9E37_79F9);
        ((h >> 20) as usize) & self.cache_mask
    }

    fn cached(&self, op: u32, a: BddRef, b: BddRef) -> Option<BddRef> {
        let e = self.cache[self.slot(op, a, b)];
        (e.a == a && e.b == b && e.op == op).then_some(e.result)
    }

    fn remember(&mut self, op: u32, a: BddRef, b: BddRef, result: BddRef) {
        let i = self.slot(op, a, b);
        self.cache[i] = CacheEntry { a, b, op, result };
    }

    /// Keeps the computed table about as large as the node arena (up to 2^24 slots).
    fn grow_cache(&mut self) {
        if self.nodes.len() > self.cache.len() && self.cache.len() < (1 << 24) {
            self.resize_cache(self.cache.len() * 4);
        }
    }

    /// Also as large as the work: an operation that makes few nodes but recurses much (an
    /// `or_and` whose result is mostly known) needs its subproblems remembered, or it
    /// recomputes them exponentially often (`afford_25`: seconds at 300k nodes, no
    /// progress, with a table sized by nodes alone). Called every [`STEPS_PER_CHECK`] steps.
    fn grow_cache_for_work(&mut self) {
        self.steps_since_growth += STEPS_PER_CHECK as usize;
        if self.steps_since_growth > 4 * self.cache.len() && self.cache.len() < (1 << 22) {
            self.resize_cache(self.cache.len() * 4);
        }
    }

    /// A computed table of `size` slots, keeping the entries it has.
    fn resize_cache(&mut self, size: usize) {
        let old = std::mem::replace(&mut self.cache, vec![EMPTY_ENTRY; size]);
        self.cache_mask = size - 1;
        self.steps_since_growth = 0;
        for e in old.into_iter().filter(|e| e.op != EMPTY_ENTRY.op) {
            self.remember(e.op, e.a, e.b, e.result);
        }
    }

    pub fn level(&self, f: BddRef) -> u32 {
        self.nodes[f as usize].level
    }

    fn mk(&mut self, level: u32, lo: BddRef, hi: BddRef) -> Result<BddRef, Exhausted> {
        if lo == hi {
            return Ok(lo);
        }
        let node = BddNode { level, lo, hi };
        let (slot, hash) = match self.unique.probe(&self.nodes, node) {
            Probe::Found(r) => return Ok(r),
            Probe::Vacant { slot, hash } => (slot, hash),
        };
        if self.nodes.len() >= self.max_nodes {
            if let Some(limits) = self.limits {
                limits
                    .peak_nodes
                    .fetch_max(self.nodes.len(), Ordering::Relaxed);
            }
            self.release();
            return Err(Exhausted::Nodes);
        }
        let r = self.nodes.len() as BddRef;
        self.nodes.push(node);
        self.unique.fill(slot, hash, r);
        if self.nodes.len() & CHECK_EVERY == 0 {
            self.grow_cache();
            self.check()?;
        }
        Ok(r)
    }

    /// The same manager without the shared budgets.
    pub fn detach(mut self) -> Bdd<'static> {
        self.release();
        Bdd {
            nodes: self.nodes,
            unique: self.unique,
            cache: self.cache,
            cache_mask: self.cache_mask,
            max_nodes: self.max_nodes,
            limits: None,
            reported: 0,
            status: self.status,
            steps: 0,
            steps_since_growth: 0,
        }
    }

    /// The function "variable at `level` is true".
    pub fn var(&mut self, level: u32) -> Result<BddRef, Exhausted> {
        self.mk(level, FALSE, TRUE)
    }

    fn cofactors(&self, f: BddRef, level: u32) -> (BddRef, BddRef) {
        let n = self.nodes[f as usize];
        if n.level == level {
            (n.lo, n.hi)
        } else {
            (f, f)
        }
    }

    pub fn and(&mut self, a: BddRef, b: BddRef) -> Result<BddRef, Exhausted> {
        self.apply(OP_AND, a, b)
    }

    pub fn or(&mut self, a: BddRef, b: BddRef) -> Result<BddRef, Exhausted> {
        self.apply(OP_OR, a, b)
    }

    /// Counts one recursive step of an operation; every [`STEPS_PER_CHECK`] steps the computed
    /// table may grow with the work and the clock and the cancel flag are looked at.
    #[inline]
    fn step(&mut self) -> Result<(), Exhausted> {
        self.steps += 1;
        if self.steps == STEPS_PER_CHECK {
            self.steps = 0;
            self.grow_cache_for_work();
            self.check_clock()?;
        }
        Ok(())
    }

    /// Shannon-expansion apply of a commutative operator (`OP_AND` or `OP_OR`).
    fn apply(&mut self, op: u32, a: BddRef, b: BddRef) -> Result<BddRef, Exhausted> {
        let (absorbing, identity) = if op == OP_AND {
            (FALSE, TRUE)
        } else {
            (TRUE, FALSE)
        };
        if a == absorbing || b == absorbing {
            return Ok(absorbing);
        }
        if a == identity {
            return Ok(b);
        }
        if b == identity || a == b {
            return Ok(a);
        }
        let (a, b) = if a < b { (a, b) } else { (b, a) };
        if let Some(r) = self.cached(op, a, b) {
            return Ok(r);
        }
        self.step()?;
        let level = self.level(a).min(self.level(b));
        let (a0, a1) = self.cofactors(a, level);
        let (b0, b1) = self.cofactors(b, level);
        let lo = self.apply(op, a0, b0)?;
        let hi = self.apply(op, a1, b1)?;
        let r = self.mk(level, lo, hi)?;
        self.remember(op, a, b, r);
        Ok(r)
    }

    /// `f ∨ (a ∧ b)` in one pass, without building `a ∧ b` (the fixpoint's elimination and
    /// back-substitution add such terms to a row: `smokers_100` built 3.5M nodes of them for
    /// a 1.1M-node answer).
    pub fn or_and(&mut self, f: BddRef, a: BddRef, b: BddRef) -> Result<BddRef, Exhausted> {
        if a == FALSE || b == FALSE || f == TRUE || f == a || f == b {
            return Ok(f); // `f ∨ (f ∧ b)` is `f`
        }
        if a == TRUE || a == b {
            return self.or(f, b);
        }
        if b == TRUE {
            return self.or(f, a);
        }
        if f == FALSE {
            return self.and(a, b);
        }
        let (a, b) = if a < b { (a, b) } else { (b, a) };
        let op = OP_OR_AND + f;
        if let Some(r) = self.cached(op, a, b) {
            return Ok(r);
        }
        self.step()?;
        let level = self.level(f).min(self.level(a)).min(self.level(b));
        let (f0, f1) = self.cofactors(f, level);
        let (a0, a1) = self.cofactors(a, level);
        let (b0, b1) = self.cofactors(b, level);
        let lo = self.or_and(f0, a0, b0)?;
        let hi = self.or_and(f1, a1, b1)?;
        let r = self.mk(level, lo, hi)?;
        self.remember(op, a, b, r);
        Ok(r)
    }

    pub fn not(&mut self, a: BddRef) -> Result<BddRef, Exhausted> {
        if a == TRUE {
            return Ok(FALSE);
        }
        if a == FALSE {
            return Ok(TRUE);
        }
        if let Some(r) = self.cached(OP_NOT, a, 0) {
            return Ok(r);
        }
        let n = self.nodes[a as usize];
        let lo = self.not(n.lo)?;
        let hi = self.not(n.hi)?;
        let r = self.mk(n.level, lo, hi)?;
        self.remember(OP_NOT, a, 0, r);
        self.remember(OP_NOT, r, 0, a);
        Ok(r)
    }

    /// Garbage collection: keeps only the nodes reachable from `roots` and rewrites `roots`
    /// to their new indices. The survivors keep their relative order (children stay below
    /// their parents), the unique table is rebuilt for them and the computed table keeps the
    /// entries whose operands and result survive, so every other `BddRef` into this manager
    /// becomes invalid.
    pub fn compact(&mut self, roots: &mut [BddRef]) {
        const DEAD: BddRef = BddRef::MAX;
        let seen = self.reachable(roots);
        let mut new_index = vec![DEAD; self.nodes.len()];
        new_index[FALSE as usize] = FALSE;
        new_index[TRUE as usize] = TRUE;
        let mut next = 2;
        for i in 2..self.nodes.len() {
            if seen[i] {
                let n = self.nodes[i];
                self.nodes[next] = BddNode {
                    level: n.level,
                    lo: new_index[n.lo as usize],
                    hi: new_index[n.hi as usize],
                };
                new_index[i] = next as BddRef;
                next += 1;
            }
        }
        self.nodes.truncate(next);
        // The old table goes first: both at once were the collection's peak.
        self.unique = UniqueTable::with_capacity(0);
        self.unique = UniqueTable::of(&self.nodes);
        let slots = self.cache.len();
        let old_cache = std::mem::replace(&mut self.cache, vec![EMPTY_ENTRY; slots]);
        for e in old_cache {
            if e.op == EMPTY_ENTRY.op {
                continue;
            }
            let (a, b, result) = (
                new_index[e.a as usize],
                new_index[e.b as usize],
                new_index[e.result as usize],
            );
            // An `or_and` entry's third operand is in its tag.
            let op = match e.op.checked_sub(OP_OR_AND) {
                Some(f) if new_index[f as usize] == DEAD => continue,
                Some(f) => OP_OR_AND + new_index[f as usize],
                None => e.op,
            };
            if a != DEAD && b != DEAD && result != DEAD {
                // Slots depend on the operands: re-insert under the new indices.
                self.remember(op, a, b, result);
            }
        }
        for r in roots.iter_mut() {
            *r = new_index[*r as usize];
        }
    }

    /// Marks the nodes reachable from `roots` (children have smaller indices: one reverse sweep).
    pub fn reachable(&self, roots: &[BddRef]) -> Vec<bool> {
        let mut seen = vec![false; self.nodes.len()];
        for &r in roots {
            seen[r as usize] = true;
        }
        for i in (2..self.nodes.len()).rev() {
            if seen[i] {
                let n = self.nodes[i];
                seen[n.lo as usize] = true;
                seen[n.hi as usize] = true;
            }
        }
        seen
    }

    /// Number of nodes reachable from `roots` (terminals excluded).
    pub fn size(&self, roots: &[BddRef]) -> usize {
        self.reachable(roots).iter().skip(2).filter(|&&s| s).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// `or_and(f, a, b)` is the node of `f ∨ (a ∧ b)` (canonicity: the same index) on random
    /// functions of six variables, before and after a collection that keeps its cache entries.
    #[test]
    fn or_and_is_or_of_and() {
        let mut bdd = Bdd::new(1 << 20);
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let mut pool: Vec<BddRef> = (0..6).map(|v| bdd.var(v).unwrap()).collect();
        for _ in 0..60 {
            let (x, y) = (
                pool[next() as usize % pool.len()],
                pool[next() as usize % pool.len()],
            );
            let f = match next() % 3 {
                0 => bdd.and(x, y),
                1 => bdd.or(x, y),
                _ => bdd.not(x),
            };
            pool.push(f.unwrap());
        }
        for round in 0..2 {
            for _ in 0..300 {
                let pick = |r: u64| pool[r as usize % pool.len()];
                let (f, a, b) = (pick(next()), pick(next()), pick(next()));
                let fused = bdd.or_and(f, a, b).unwrap();
                let ab = bdd.and(a, b).unwrap();
                assert_eq!(fused, bdd.or(f, ab).unwrap(), "round {round}");
            }
            bdd.compact(&mut pool);
        }
    }

    /// A report names an atom of the component being compiled, by the namer the budgets
    /// carry; the last report (finished) names none.
    #[test]
    fn progress_reports_name_the_component_being_compiled() {
        let seen: Arc<Mutex<Vec<Progress>>> = Arc::default();
        let sink = seen.clone();
        let mut limits = Limits::new(None, usize::MAX);
        limits.progress = Some(ProgressHook(Arc::new(move |p: &Progress| {
            sink.lock().expect("lock").push(p.clone())
        })));
        let name = |n: u32| format!("hits(o{n},o2)");
        limits.atom_name = Some(AtomNamer(&name));
        let mut bdd = Bdd::new(1000);
        bdd.limits = Some(&limits);
        bdd.status.component_atoms = 38;
        bdd.status.component_first = Some(7);
        bdd.status.last_report -= REPORT_EVERY;
        bdd.report(false);
        bdd.report(false); // too soon after the first: not reported
        bdd.report(true);
        let seen = seen.lock().expect("lock");
        assert_eq!(seen.len(), 2);
        assert_eq!(seen[0].component_atom.as_deref(), Some("hits(o7,o2)"));
        assert_eq!(seen[0].component_atoms, 38);
        assert!(seen[1].finished && seen[1].component_atom.is_none());
    }
}
