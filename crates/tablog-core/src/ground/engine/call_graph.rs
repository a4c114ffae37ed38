//! The calls a grounding made, for learning: per table, the tables its clauses called and the
//! choice leaves they reached, failed derivations included. ProbLog grounds each example on
//! its own and keeps every probabilistic fact its grounding touched, so a fact met only on a
//! failed branch still counts for the example (see `lfi::plan_example`); recorded only when
//! [`GroundOptions::record_calls`](crate::ground::GroundOptions) asks for it.

use super::Engine;
use crate::ground::ground_program::NodeId;
use rustc_hash::FxHashSet;

#[derive(Clone, Debug, Default)]
pub struct CallGraph {
    /// Per table: the tables its evaluation called (sorted, without repeats once grounding
    /// ends).
    pub callees: Vec<Vec<u32>>,
    /// Per table: the choice leaves its evaluation reached.
    pub choices: Vec<Vec<NodeId>>,
    /// The table of each query target, in `GroundProgram::queries` order (`None` for a
    /// builtin or control construct queried directly).
    pub query_tables: Vec<Option<u32>>,
    /// The tables being evaluated, innermost last (while grounding).
    running: Vec<u32>,
}

impl CallGraph {
    /// The choice leaves touched by evaluating the given tables and everything they called.
    pub fn touched(&self, roots: &[u32]) -> FxHashSet<NodeId> {
        let mut seen = vec![false; self.callees.len()];
        let mut stack: Vec<u32> = roots.to_vec();
        let mut out = FxHashSet::default();
        while let Some(t) = stack.pop() {
            let Some(slot) = seen.get_mut(t as usize) else {
                continue;
            };
            if std::mem::replace(slot, true) {
                continue;
            }
            out.extend(self.choices[t as usize].iter().copied());
            stack.extend(self.callees[t as usize].iter().copied());
        }
        out
    }

    fn slot(&mut self, t: u32) {
        let n = t as usize + 1;
        if self.callees.len() < n {
            self.callees.resize_with(n, Vec::new);
            self.choices.resize_with(n, Vec::new);
        }
    }

    /// Sorts and deduplicates the lists (a table re-run to its fixpoint repeats its calls).
    pub(crate) fn finish(&mut self) {
        for list in &mut self.callees {
            list.sort_unstable();
            list.dedup();
        }
        for list in &mut self.choices {
            list.sort_unstable();
            list.dedup();
        }
    }
}

impl Engine<'_> {
    /// Table `t`'s clauses start (or end) running.
    pub(super) fn enter_table(&mut self, t: u32) {
        if let Some(g) = &mut self.call_graph {
            g.slot(t);
            g.running.push(t);
        }
    }

    pub(super) fn leave_table(&mut self) {
        if let Some(g) = &mut self.call_graph {
            g.running.pop();
        }
    }

    /// The running table calls table `t`.
    pub(super) fn record_call(&mut self, t: u32) {
        if let Some(g) = &mut self.call_graph {
            g.slot(t);
            if let Some(&caller) = g.running.last() {
                g.callees[caller as usize].push(t);
            }
        }
    }

    /// The running table reaches choice leaf `n`.
    pub(super) fn record_choice(&mut self, n: NodeId) {
        if let Some(g) = &mut self.call_graph {
            if let Some(&t) = g.running.last() {
                g.choices[t as usize].push(n);
            }
        }
    }
}
