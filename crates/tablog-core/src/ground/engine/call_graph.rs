//! The calls a grounding made, for learning: per table, the tables its clauses called and the
//! choice leaves they reached, failed derivations included. ProbLog grounds each example on
//! its own and keeps every probabilistic fact its grounding touched, so a fact met only on a
//! failed branch still counts for the example (see `lfi::plan_example`); recorded only when
//! [`GroundOptions::record_calls`](crate::ground::GroundOptions) asks for it. The record itself
//! is [`CallGraph`](crate::ground::ground_program::CallGraph).

use super::Engine;
use crate::ground::ground_program::NodeId;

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
                // A table re-run to its fixpoint repeats its calls: keep the list short.
                let callees = &mut g.callees[caller as usize];
                if callees.last() != Some(&t) {
                    callees.push(t);
                }
            }
        }
    }

    /// The running table reaches choice leaf `n`.
    pub(super) fn record_choice(&mut self, n: NodeId) {
        if let Some(g) = &mut self.call_graph {
            if let Some(&t) = g.running.last() {
                let choices = &mut g.choices[t as usize];
                if choices.last() != Some(&n) {
                    choices.push(n);
                }
            }
        }
    }
}
