//! The control constructs: the goal dispatcher [`Engine::solve`] (conjunction, disjunction,
//! if-then-else, negation as failure, `call/N`, the probabilistic choice, then builtins and
//! user predicates) and the collection of a goal's solutions as conjunctions of literals.

use super::{Cont, Engine, Halt, Res};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::Lit;
use crate::ground::heap::TermRef;
use crate::ir::symbol::sym;
use crate::ir::term::{Cell, PredKey};

impl Engine<'_> {
    /// Solves a goal term; `k` runs once per solution with the bindings in place.
    pub fn solve(&mut self, goal: TermRef, k: Cont) -> Res {
        self.tick()?;
        let g = self.heap.deref(goal);
        self.current_goal = g;
        let (f, n, args) = match self.heap.cell(g) {
            Cell::Atom(a) => (a, 0, g + 1),
            Cell::Functor(f, n) => (f, n, g + 1),
            Cell::Ref(_) => {
                return Err(self.error(
                    ErrorClass::CallModeError,
                    "tablog::ground::instantiation",
                    "instantiation error: a goal is an unbound variable".into(),
                ))
            }
            _ => {
                let shown = self.show(g);
                return Err(self.error(
                    ErrorClass::CallModeError,
                    "tablog::ground::not_callable",
                    format!("type error: `{shown}` is not callable"),
                ));
            }
        };
        match (f, n) {
            (sym::TRUE, 0) => k(self),
            (sym::FAIL | sym::FALSE, 0) => Ok(()),
            (sym::COMMA, 2) => {
                let b = args + 1;
                self.solve(args, &mut |e: &mut Engine| e.solve(b, k))
            }
            (sym::SEMI, 2) => {
                let left = self.heap.deref(args);
                if let Cell::Functor(sym::ARROW, 2) = self.heap.cell(left) {
                    return self.if_then_else(left + 1, left + 2, Some(args + 1), false, k);
                }
                if let Cell::Functor(sym::SOFT_ARROW, 2) = self.heap.cell(left) {
                    return self.if_then_else(left + 1, left + 2, Some(args + 1), true, k);
                }
                self.solve(args, k)?;
                self.solve(args + 1, k)
            }
            (sym::ARROW, 2) => self.if_then_else(args, args + 1, None, false, k),
            (sym::SOFT_ARROW, 2) => self.if_then_else(args, args + 1, None, true, k),
            (sym::NOT_PROVABLE | sym::NOT, 1) => self.negation(args, k),
            (sym::CALL, n) if n >= 1 => {
                let target = self.add_args(args, n - 1, args + 1)?;
                self.solve(target, k)
            }
            (sym::CHOICE, 5) => self.choice(args, k),
            (sym::CUT, 0) => Err(self.error(
                ErrorClass::UnsupportedFeature,
                "tablog::ground::cut",
                "cut (!) is not supported in ProbLog programs".into(),
            )),
            _ => {
                if let Some(b) = self.builtin(PredKey { name: f, arity: n }) {
                    return b(self, args, k);
                }
                self.call_user(g, PredKey { name: f, arity: n }, k)
            }
        }
    }

    /// `call(G, A1, ..., An)`: G with extra arguments appended.
    pub fn add_args(
        &mut self,
        goal: TermRef,
        extra: u32,
        first_extra: TermRef,
    ) -> Result<TermRef, Halt> {
        if extra == 0 {
            return Ok(goal);
        }
        let g = self.heap.deref(goal);
        let (f, n) = match self.heap.cell(g) {
            Cell::Atom(a) => (a, 0),
            Cell::Functor(f, n) => (f, n),
            _ => {
                return Err(self.error(
                    ErrorClass::CallModeError,
                    "tablog::ground::call",
                    "call/N needs a callable first argument".into(),
                ))
            }
        };
        let mut args: Vec<TermRef> = (1..=n).map(|k| g + k).collect();
        args.extend((0..extra).map(|k| first_extra + k));
        Ok(self.heap.compound(f, &args))
    }

    /// Collects every solution of `goal` as the conjunction of literals it needed. Bindings are
    /// undone; `on_solution` may inspect the heap at each solution.
    pub fn all_solutions(
        &mut self,
        goal: TermRef,
        on_solution: &mut dyn FnMut(&mut Engine, &[Lit]) -> Res,
    ) -> Res {
        let base = self.lits.len();
        self.solve(goal, &mut |e: &mut Engine| {
            let lits: Vec<Lit> = e.lits[base..].to_vec();
            on_solution(e, &lits)
        })
    }

    pub(super) fn negation(&mut self, goal: TermRef, k: Cont) -> Res {
        let mut bodies: Vec<Vec<Lit>> = Vec::new();
        let cycle = self.solutions_outside_cycles(goal, &mut |_, lits| {
            bodies.push(lits.to_vec());
            Ok(())
        })?;
        if let Some(low) = cycle {
            let involved = self.tables_from(low);
            let shown = self.show(goal);
            let mut d = Diagnostic::new(
                ErrorClass::NegativeCycle,
                "tablog::ground::negative_cycle",
                format!(
                    "negative cycle: `\\+ {shown}` depends on itself (through {})",
                    involved.join(", ")
                ),
            )
            .at(self.here(), "negation inside the cycle")
            .help("ProbLog requires stratified negation: no atom may depend on its own negation");
            for &c in self.clause_stack.iter().rev().skip(1).take(4) {
                d = d.also(self.prog.clauses[c as usize].span, "part of the cycle");
            }
            return Err(Halt::Error(Box::new(d)));
        }
        if bodies.is_empty() {
            return k(self);
        }
        match self.or_node(bodies)? {
            None => Ok(()),
            Some(l) => self.with_lit(l.negate(), k),
        }
    }
}
