//! Untabled proof enumeration for `findall/3`: plain SLD resolution without tables, so every
//! proof is a solution (as ProbLog counts them), within bounds beyond which the caller falls
//! back to tabled answers.

use super::{Cont, Engine, Halt, Res};
use crate::ground::ground_program::Lit;
use crate::ground::heap::TermRef;
use crate::ir::term::PredKey;

/// The state of an untabled proof enumeration: its commit tag and how far it may go.
#[derive(Clone, Copy)]
pub(super) struct Untabled {
    tag: u32,
    depth: u32,
    steps: u32,
}

/// Bounds of an untabled enumeration; beyond them `findall/3` falls back to tabled answers.
const UNTABLED_DEPTH: u32 = 2_000;
const UNTABLED_STEPS: u32 = 100_000;

impl Engine<'_> {
    /// Solves `goal` by plain SLD resolution (no tables), so every proof is a solution, as
    /// ProbLog's `findall/3` counts them. `Ok(false)` if the enumeration went beyond its bounds
    /// (a recursion tables would have cut); the caller then uses tabled answers instead.
    pub fn proofs_untabled(
        &mut self,
        goal: TermRef,
        on_solution: &mut dyn FnMut(&mut Engine, &[Lit]) -> Res,
    ) -> Result<bool, Halt> {
        if self.untabled.is_some() {
            // Nested in an enumeration: share its bounds (and its fallback).
            return self.all_solutions(goal, on_solution).map(|()| true);
        }
        let tag = self.fresh_tag();
        let saved = self.untabled.replace(Untabled {
            tag,
            depth: 0,
            steps: 0,
        });
        let r = self.all_solutions(goal, on_solution);
        self.untabled = saved;
        match r {
            Err(Halt::Commit(t)) if t == tag => Ok(false),
            Err(e) => Err(e),
            Ok(()) => Ok(true),
        }
    }

    /// Inside an untabled proof enumeration, the signal that ends it (the caller then falls
    /// back to tabled answers): a side-effecting builtin must run under tables, where its
    /// call site is known and it runs once.
    pub fn leave_untabled(&self) -> Res {
        match self.untabled {
            Some(u) => Err(Halt::Commit(u.tag)),
            None => Ok(()),
        }
    }

    pub(super) fn call_untabled(&mut self, goal: TermRef, pred: PredKey, k: Cont) -> Res {
        let Some(mut u) = self.untabled else {
            return Ok(());
        };
        u.steps += 1;
        if u.depth >= UNTABLED_DEPTH || u.steps >= UNTABLED_STEPS {
            return Err(Halt::Commit(u.tag));
        }
        u.depth += 1;
        self.untabled = Some(u);
        let prog = self.prog;
        let mut result = Ok(());
        for &cid in prog.clauses_of(pred) {
            if self.retracted.contains(&cid) {
                continue;
            }
            let clause = &prog.clauses[cid as usize];
            let m = self.heap.mark();
            let base = self.heap.instantiate(&clause.template, clause.nvars);
            let unified = self.heap.unify(goal, base + clause.head);
            self.enter_clause(cid, base);
            if unified {
                result = match clause.body {
                    None => k(self),
                    Some(b) => self.solve(base + b, k),
                };
            } else {
                result = self.occurs_check();
            }
            self.leave_clause();
            self.heap.undo(m);
            if result.is_err() {
                break;
            }
        }
        if result.is_ok() {
            result = self.run_asserted(goal, pred, k);
        }
        if let Some(u) = self.untabled.as_mut() {
            u.depth -= 1;
        }
        result
    }
}
