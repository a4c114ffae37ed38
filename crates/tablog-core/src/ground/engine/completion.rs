//! SCC completion of the tables (local scheduling): the completion stack, the low-links that
//! calls to incomplete tables lower, the fixpoint iteration of an SCC's leader, and solving a
//! goal completely outside any cycle (negation and the collecting builtins need it).

use super::tables::TableState;
use super::{Engine, Halt, Res};
use crate::diagnostics::ErrorClass;
use crate::ground::ground_program::Lit;
use crate::ground::heap::TermRef;
use rustc_hash::FxHashMap;

impl Engine<'_> {
    /// Evaluates a table if it is new; records consumption of incomplete tables.
    pub fn ensure_evaluated(&mut self, t: u32) -> Res {
        match self.tables[t as usize].state {
            TableState::Complete => Ok(()),
            TableState::Incomplete { dfn } if dfn == u32::MAX => self.evaluate(t),
            TableState::Incomplete { dfn } => {
                self.cur_low = self.cur_low.min(dfn);
                self.consumptions += 1;
                Ok(())
            }
        }
    }

    fn evaluate(&mut self, t: u32) -> Res {
        self.depth += 1;
        if self.depth > self.budget.max_depth {
            self.depth -= 1;
            return Err(self.error(
                ErrorClass::GroundingLimit,
                "tablog::ground::depth_budget",
                format!(
                    "call depth exceeds {}: is there an unbounded recursion?",
                    self.budget.max_depth
                ),
            ));
        }
        let dfn = self.scc_stack.len() as u32;
        self.scc_stack.push(t);
        self.tables[t as usize].state = TableState::Incomplete { dfn };
        let saved_low = std::mem::replace(&mut self.cur_low, dfn);
        let saved_consumptions = self.consumptions;
        let r = self.evaluate_scc(t, dfn, saved_consumptions);
        self.depth -= 1;
        let low = self.cur_low;
        r?;
        if low >= dfn {
            for i in dfn as usize..self.scc_stack.len() {
                let m = self.scc_stack[i];
                let table = &mut self.tables[m as usize];
                table.state = TableState::Complete;
                table.answer_index = FxHashMap::default();
                table.packed.complete();
                self.canonicalise(m);
                self.tables[m as usize].answers.shrink_to_fit();
            }
            self.scc_stack.truncate(dfn as usize);
            self.cur_low = saved_low;
            self.consumptions = saved_consumptions;
        } else {
            self.cur_low = saved_low.min(low);
        }
        Ok(())
    }

    fn evaluate_scc(&mut self, t: u32, dfn: u32, saved_consumptions: u64) -> Res {
        self.run_clauses(t)?;
        if self.cur_low < dfn || self.consumptions == saved_consumptions {
            return Ok(());
        }
        // Leader of an SCC that consumed incomplete answers: iterate to the fixpoint.
        // Members run deepest first: a table pushed later was called (directly or not) by the
        // ones below it, so its new answers reach its callers within the same pass. Tables
        // created during a pass run once when created and join the next pass.
        loop {
            // One pass can be slow (answers that grow each pass): make this tick check the
            // time budget and the interrupt flag.
            self.next_check = 0;
            self.tick()?;
            let before = self.changes;
            let top = self.scc_stack.len();
            for i in (dfn as usize..top).rev() {
                let m = self.scc_stack[i];
                self.run_clauses(m)?;
            }
            if self.changes == before {
                return Ok(());
            }
        }
    }

    /// Solves `goal` completely, as negation and the collecting builtins need. Returns the
    /// low-link reached if the goal consumed a table that is still incomplete below it (the
    /// caller is then inside a cycle through `goal`), `None` otherwise.
    pub fn solutions_outside_cycles(
        &mut self,
        goal: TermRef,
        on_solution: &mut dyn FnMut(&mut Engine, &[Lit]) -> Res,
    ) -> Result<Option<u32>, Halt> {
        let height = self.scc_stack.len() as u32;
        let saved_low = std::mem::replace(&mut self.cur_low, u32::MAX);
        let r = self.all_solutions(goal, on_solution);
        let low = std::mem::replace(&mut self.cur_low, saved_low);
        r?;
        Ok((low < height).then_some(low))
    }

    /// Names of the tables from stack position `low` up (for cycle diagnostics).
    pub fn tables_from(&self, low: u32) -> Vec<String> {
        let mut involved: Vec<String> = self.scc_stack[low as usize..]
            .iter()
            .map(|&t| self.keys.show(self.tables[t as usize].key, &self.interner))
            .collect();
        involved.dedup();
        involved
    }
}
