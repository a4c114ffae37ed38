//! The dynamic database while grounding: clauses added by `assertz/1`, clauses removed by
//! `retract/1` and `retractall/1` (ProbLog's `library(assert)`).
//!
//! As in ProbLog, a change is seen by the calls made after it: every change forgets the
//! completed tables (ProbLog resets its tabling cache), so a later call of the same variant is
//! evaluated again against the changed database. Tables still being evaluated are kept.

use super::tables::TableState;
use super::{Cont, Engine, Res};
use crate::ground::heap::{KeyId, TermRef};
use crate::ir::symbol::sym;
use crate::ir::term::{Cell, PredKey};

impl Engine<'_> {
    /// Runs the clauses `assertz/1` added for `pred` (those present when the call starts).
    pub(super) fn run_asserted(&mut self, goal: TermRef, pred: PredKey, k: Cont) -> Res {
        let Some(keys) = self.asserted.get(&pred).cloned() else {
            return Ok(());
        };
        for key in keys {
            let m = self.heap.mark();
            let (head, body) = self.decode_clause(key);
            let r = if self.heap.unify(goal, head) {
                match body {
                    None => k(self),
                    Some(b) => self.solve(b, k),
                }
            } else {
                Ok(())
            };
            self.heap.undo(m);
            r?;
        }
        Ok(())
    }

    /// Decodes an asserted clause onto the heap: its head and its body, if it is a rule.
    fn decode_clause(&mut self, key: KeyId) -> (TermRef, Option<TermRef>) {
        let c = self.keys.decode(key, &mut self.heap);
        let d = self.heap.deref(c);
        match self.heap.cell(d) {
            Cell::Functor(sym::NECK, 2) => (d + 1, Some(d + 2)),
            _ => (d, None),
        }
    }

    /// Adds a clause (`H` or `(H :- B)`, already checked to be callable) at the end of `pred`.
    pub fn assert_clause(&mut self, pred: PredKey, clause: TermRef) {
        let key = self.keys.encode(&self.heap, clause);
        let clauses = self.asserted.entry(pred).or_default();
        if !clauses.contains(&key) {
            clauses.push(key);
            self.forget_complete_tables();
        }
    }

    /// Removes the first clause of `pred` whose head unifies with `head` (`all`: every such
    /// clause). Program clauses come before asserted ones. Returns whether one was removed.
    pub fn retract_clauses(&mut self, pred: PredKey, head: TermRef, all: bool) -> bool {
        let mut removed = false;
        let prog = self.prog;
        for &cid in prog.clauses_of(pred) {
            if self.retracted.contains(&cid) {
                continue;
            }
            let clause = &prog.clauses[cid as usize];
            let m = self.heap.mark();
            let base = self.heap.instantiate(&clause.template, clause.nvars);
            let hit = self.heap.unify(head, base + clause.head);
            self.heap.undo(m);
            if hit {
                self.retracted.insert(cid);
                removed = true;
                if !all {
                    break;
                }
            }
        }
        if all || !removed {
            let keys = self.asserted.get(&pred).cloned().unwrap_or_default();
            let mut kept = Vec::with_capacity(keys.len());
            for key in keys {
                let m = self.heap.mark();
                let (h, _) = self.decode_clause(key);
                let hit = (all || !removed) && self.heap.unify(head, h);
                self.heap.undo(m);
                if hit {
                    removed = true;
                } else {
                    kept.push(key);
                }
            }
            if let Some(v) = self.asserted.get_mut(&pred) {
                *v = kept;
            }
        }
        if removed {
            self.forget_complete_tables();
        }
        removed
    }

    /// Drops the completed tables from the variant index, so later calls evaluate afresh in new
    /// tables, whose answers get new nodes (the old ones keep the derivations made before the
    /// change, for the goals that already used them).
    fn forget_complete_tables(&mut self) {
        self.naive_reruns = true;
        let tables = &self.tables;
        self.table_of
            .retain(|_, t| tables[*t as usize].state != TableState::Complete);
    }
}
