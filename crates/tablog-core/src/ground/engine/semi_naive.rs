//! Semi-naive re-runs inside an SCC: when the leader re-runs a member table, a derivation all
//! of whose consumed answers are older than the member's previous run was found by that run,
//! so it is neither enumerated again (at the body's last call) nor recorded again.
//!
//! Time is the run clock: every clause run of a table takes the next tick, and every answer is
//! stamped with the tick that was current when it was added. An answer is *old* for a re-run
//! of table `m` when its stamp is below the tick of `m`'s previous run; answers are appended in
//! time order, so a table's old answers are a prefix of its list.
//!
//! Why it is exact: by induction over `m`'s runs, a run that starts at tick `s` leaves every
//! derivation whose consumed answers all carry stamps below `s` recorded. The first run
//! enumerates everything; a re-run enumerates (and records) at least every derivation with one
//! answer stamped at or after the previous run's tick, and the previous run left the others.
//! This needs each clause body to be a function of the answers it consumes: it holds for
//! conjunctions of user calls, choices and the pure builtins of [`PURE_BUILTINS`] (a body with
//! anything else, a goal that collects solutions or changes the database, is re-run in full),
//! and not after `assertz/1` or `retract/1` changed the database, nor once the 31-bit run
//! clock is used up (re-runs are naive from then on: [`Engine::naive_reruns`]).

use super::Engine;
use crate::ground::heap::TermRef;
use crate::ir::program::{Clause, ClauseId};
use crate::ir::symbol::sym;
use crate::ir::term::{Cell, PredKey};

/// Builtins whose solutions depend only on their arguments' bindings.
const PURE_BUILTINS: &[(&str, u32)] = &[
    ("=", 2),
    ("\\=", 2),
    ("==", 2),
    ("\\==", 2),
    ("@<", 2),
    ("@>", 2),
    ("@=<", 2),
    ("@>=", 2),
    ("is", 2),
    ("<", 2),
    (">", 2),
    ("=<", 2),
    (">=", 2),
    ("=:=", 2),
    ("=\\=", 2),
    ("var", 1),
    ("nonvar", 1),
    ("atom", 1),
    ("number", 1),
    ("integer", 1),
    ("float", 1),
    ("atomic", 1),
    ("compound", 1),
    ("callable", 1),
    ("is_list", 1),
    ("ground", 1),
    ("functor", 3),
    ("arg", 3),
    ("=..", 2),
    ("succ", 2),
    ("plus", 3),
    ("between", 3),
    ("length", 2),
    ("member", 2),
    ("memberchk", 2),
    ("append", 3),
];

/// What a clause body allows a re-run to skip.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum BodyShape {
    /// Not yet looked at.
    Unknown,
    /// Something other than user calls, choices and pure builtins: re-run in full.
    Opaque,
    /// A conjunction of user calls, choices and pure builtins; the template index of the root
    /// of its last user call (`u32::MAX` if it calls none).
    Simple { last_call: u32 },
}

/// A clause of a table being re-run semi-naively.
pub(super) struct SemiFrame {
    /// The table whose clause this is.
    pub(super) table: u32,
    /// `clause_stack.len()` inside the clause: consumptions at another depth are not its own.
    pub(super) depth: usize,
    /// The heap base of the clause's instance.
    pub(super) base: TermRef,
    /// See [`BodyShape::Simple`].
    pub(super) last_call: u32,
    /// The tick of the table's previous run: answers stamped below it are old.
    pub(super) old_before: u32,
    /// How many new answers the derivation under construction has consumed.
    pub(super) fresh: u32,
}

impl Engine<'_> {
    /// The shape of clause `cid`'s body (computed once per clause).
    pub(super) fn body_shape(&mut self, cid: ClauseId) -> BodyShape {
        let i = cid as usize;
        if self.body_shapes.len() <= i {
            self.body_shapes.resize(i + 1, BodyShape::Unknown);
        }
        if self.body_shapes[i] == BodyShape::Unknown {
            let prog = self.prog;
            let clause = &prog.clauses[i];
            let shape = match clause.body {
                None => BodyShape::Simple {
                    last_call: u32::MAX,
                },
                Some(b) => {
                    let mut last_call = u32::MAX;
                    if self.simple_goals(clause, b, &mut last_call) {
                        BodyShape::Simple { last_call }
                    } else {
                        BodyShape::Opaque
                    }
                }
            };
            self.body_shapes[i] = shape;
        }
        self.body_shapes[i]
    }

    /// Whether the goal at template index `at` is a conjunction of simple goals; records the
    /// index of the last user call met (goals are visited left to right).
    fn simple_goals(&mut self, clause: &Clause, at: u32, last_call: &mut u32) -> bool {
        let cells = &clause.template.cells;
        let (f, n) = match cells.get(at as usize) {
            Some(Cell::Atom(a)) => (*a, 0),
            Some(Cell::Functor(f, n)) => (*f, *n),
            Some(Cell::Ref(j)) if *j != at => return self.simple_goals(clause, *j, last_call),
            _ => return false,
        };
        match (f, n) {
            (sym::COMMA, 2) => {
                self.simple_goals(clause, at + 1, last_call)
                    && self.simple_goals(clause, at + 2, last_call)
            }
            (sym::TRUE, 0) | (sym::CHOICE, 5) => true,
            (
                sym::SEMI
                | sym::ARROW
                | sym::SOFT_ARROW
                | sym::NOT_PROVABLE
                | sym::NOT
                | sym::CALL
                | sym::CUT
                | sym::FAIL
                | sym::FALSE,
                _,
            ) => false,
            _ => {
                let pred = PredKey { name: f, arity: n };
                if self.builtin(pred).is_some() {
                    let name = self.name(f);
                    PURE_BUILTINS.contains(&(name, n))
                } else if self.prog.is_defined(pred) && !self.prog.negated.contains(&pred) {
                    *last_call = at;
                    true
                } else {
                    false
                }
            }
        }
    }

    /// The semi-naive frame of the clause running directly here, if any: its index.
    pub(super) fn semi_frame_here(&self) -> Option<usize> {
        let i = self.semi.len().checked_sub(1)?;
        let f = &self.semi[i];
        (f.depth == self.clause_stack.len()
            && self.clause_bases.last() == Some(&f.base)
            && !self.naive_reruns)
            .then_some(i)
    }
}
