//! The resolution engine: depth-first SLD resolution in continuation-passing style, with
//! variant tabling of every user-predicate call.
//!
//! Tables and completion follow an SCC discipline (as in SLG resolution with local scheduling):
//! a new call pushes its table on the completion stack and runs its clauses once. Calls to a
//! table still on the stack consume the answers found so far and lower the caller's low-link.
//! A table whose low-link is its own stack position leads an SCC: if anything in it consumed an
//! incomplete table, all members are re-run until a full pass adds no answer and no derivation,
//! then they complete together. Each derivation adds a body (the probabilistic literals met on
//! the way) to the answer atom's node, so the tables double as the ground program.

mod choice;
mod database;
mod index;
mod proofs;

use super::builtins::{Builtin, Builtins};
use super::ground_program::{GroundProgram, Lit, Node, NodeId, NodeKind};
use super::heap::{Heap, KeyId, KeyStore, TermRef};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::pretty::TermPrinter;
use crate::ir::program::{ClauseId, Program};
use crate::ir::symbol::{sym, Interner, Sym};
use crate::ir::term::{Cell, PredKey};
use crate::source::Span;
use rustc_hash::{FxHashMap, FxHashSet};
use std::any::Any;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Why a search stops early: an error, or a cut-like commit to a first solution.
pub enum Halt {
    Error(Box<Diagnostic>),
    Commit(u32),
}

pub type Res = Result<(), Halt>;
pub type Cont<'c> = &'c mut dyn FnMut(&mut Engine) -> Res;

/// Limits that turn runaway grounding into a clear error.
#[derive(Clone, Debug)]
pub struct Budget {
    pub max_depth: u32,
    pub max_tables: usize,
    pub max_nodes: usize,
    pub max_seconds: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            max_depth: 100_000,
            max_tables: 5_000_000,
            max_nodes: 20_000_000,
            max_seconds: 300.0,
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum TableState {
    Incomplete { dfn: u32 },
    Complete,
}

struct Table {
    key: KeyId,
    pred: PredKey,
    state: TableState,
    answers: Vec<(KeyId, NodeId)>,
    answer_set: FxHashSet<KeyId>,
}

pub struct Engine<'p> {
    pub prog: &'p Program,
    pub heap: Heap,
    pub keys: KeyStore,
    pub gp: GroundProgram,
    tables: Vec<Table>,
    table_of: FxHashMap<KeyId, u32>,
    scc_stack: Vec<u32>,
    cur_low: u32,
    consumptions: u64,
    changes: u64,
    atom_node: FxHashMap<KeyId, NodeId>,
    body_ids: FxHashMap<Box<[Lit]>, u32>,
    /// (node, body) pairs already recorded, so rediscovered derivations are dropped cheaply.
    node_bodies: FxHashSet<(NodeId, u32)>,
    /// Scratch buffer for normalising a body without allocating.
    body_scratch: Vec<Lit>,
    aux_nodes: FxHashMap<Vec<u32>, NodeId>,
    group_of: FxHashMap<KeyId, u32>,
    choice_node: FxHashMap<(u32, u32), NodeId>,
    pub lits: Vec<Lit>,
    depth: u32,
    next_tag: u32,
    steps: u64,
    started: Instant,
    pub budget: Budget,
    pub interrupt: Option<&'p AtomicBool>,
    /// The clause being executed (innermost), for error locations.
    pub clause_stack: Vec<ClauseId>,
    /// Where the current top-level goal comes from.
    pub goal_span: Span,
    /// Text written by write/1 and friends (kept off the query output).
    pub output: String,
    /// The program's names plus the atoms created while grounding (`atom_concat/3`, ...).
    pub interner: Interner,
    /// The registry the program's calls resolve against, and its answers so far.
    pub builtins: Builtins,
    builtin_cache: FxHashMap<PredKey, Option<Builtin>>,
    /// Evaluates a ground program's queries (given by the session, for `subquery/2,3`).
    pub evaluator: Option<Evaluator>,
    /// Clauses added by `assertz/1` while grounding (facts or `(H :- B)`), by predicate.
    pub asserted: FxHashMap<PredKey, Vec<KeyId>>,
    /// Program clauses removed by `retract/1` and `retractall/1` while grounding.
    pub retracted: FxHashSet<ClauseId>,
    /// Set while `findall/3` enumerates proofs without tables (see [`Engine::proofs_untabled`]).
    untabled: Option<Untabled>,
    /// The tabled call and the heap base of each clause on `clause_stack`: the call site of a
    /// side-effecting builtin (the tabletop's `tt_act/1`).
    pub clause_frames: Vec<(KeyId, TermRef)>,
    /// Per-run state of an extension's builtins (the tabletop keeps its timeline here),
    /// created by the extension's first call and dropped with the engine.
    pub extension: Option<Box<dyn Any + Send>>,
}

/// The state of an untabled proof enumeration: its commit tag and how far it may go.
#[derive(Clone, Copy)]
struct Untabled {
    tag: u32,
    depth: u32,
    steps: u32,
}

/// Bounds of an untabled enumeration; beyond them `findall/3` falls back to tabled answers.
const UNTABLED_DEPTH: u32 = 2_000;
const UNTABLED_STEPS: u32 = 100_000;

/// Probabilities of a ground program's queries given its evidence.
pub type Evaluator = fn(&GroundProgram) -> Result<Vec<f64>, Vec<Diagnostic>>;

impl<'p> Engine<'p> {
    pub fn new(prog: &'p Program, builtins: Builtins) -> Engine<'p> {
        let mut heap = Heap::default();
        heap.aliases = prog.quoted_aliases.clone();
        Engine {
            prog,
            heap,
            keys: KeyStore::default(),
            gp: GroundProgram::default(),
            tables: Vec::new(),
            table_of: FxHashMap::default(),
            scc_stack: Vec::new(),
            cur_low: u32::MAX,
            consumptions: 0,
            changes: 0,
            atom_node: FxHashMap::default(),
            body_ids: FxHashMap::default(),
            node_bodies: FxHashSet::default(),
            body_scratch: Vec::new(),
            aux_nodes: FxHashMap::default(),
            group_of: FxHashMap::default(),
            choice_node: FxHashMap::default(),
            lits: Vec::new(),
            depth: 0,
            next_tag: 0,
            steps: 0,
            started: Instant::now(),
            budget: Budget::default(),
            interrupt: None,
            clause_stack: Vec::new(),
            goal_span: Span::default(),
            output: String::new(),
            interner: prog.interner.clone(),
            builtins,
            builtin_cache: FxHashMap::default(),
            evaluator: None,
            untabled: None,
            asserted: FxHashMap::default(),
            retracted: FxHashSet::default(),
            clause_frames: Vec::new(),
            extension: None,
        }
    }

    /// The builtin registered for a predicate, if any (cached per predicate).
    pub fn builtin(&mut self, pred: PredKey) -> Option<Builtin> {
        if let Some(&b) = self.builtin_cache.get(&pred) {
            return b;
        }
        let b = self
            .builtins
            .lookup(self.interner.name(pred.name), pred.arity);
        self.builtin_cache.insert(pred, b);
        b
    }

    pub fn name(&self, s: Sym) -> &str {
        self.interner.name(s)
    }

    /// Prints a heap term.
    pub fn show(&self, t: TermRef) -> String {
        TermPrinter {
            cells: &self.heap.cells,
            interner: &self.interner,
        }
        .to_string(t)
    }

    /// The source location to blame for an error raised now.
    pub fn here(&self) -> Span {
        match self.clause_stack.last() {
            Some(&c) => self.prog.clauses[c as usize].span,
            None => self.goal_span,
        }
    }

    pub fn error(&self, class: ErrorClass, code: &'static str, message: String) -> Halt {
        Halt::Error(Box::new(
            Diagnostic::new(class, code, message).at(self.here(), "while grounding this clause"),
        ))
    }

    pub fn fresh_tag(&mut self) -> u32 {
        self.next_tag += 1;
        self.next_tag
    }

    fn tick(&mut self) -> Res {
        self.steps += 1;
        if self.steps & 0xFFF == 0 {
            if self.interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
                return Err(self.error(
                    ErrorClass::GroundingLimit,
                    "tablog::ground::interrupted",
                    "interrupted".into(),
                ));
            }
            let elapsed = self.started.elapsed().as_secs_f64();
            if elapsed > self.budget.max_seconds {
                return Err(self.error(
                    ErrorClass::GroundingLimit,
                    "tablog::ground::time_budget",
                    format!(
                        "ground stage ran out of time: grounding took longer than the {} s budget (`--timeout`); ground program so far: {} atoms and choices, {} rules",
                        self.budget.max_seconds,
                        self.gp.nodes.len(),
                        self.gp.bodies.len()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Runs `k` after pushing literal `l` on the body stack.
    pub fn with_lit(&mut self, l: Lit, k: Cont) -> Res {
        self.lits.push(l);
        let r = k(self);
        self.lits.pop();
        r
    }

    /// Solves a goal term; `k` runs once per solution with the bindings in place.
    pub fn solve(&mut self, goal: TermRef, k: Cont) -> Res {
        self.tick()?;
        let g = self.heap.deref(goal);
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

    fn negation(&mut self, goal: TermRef, k: Cont) -> Res {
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

    fn new_node(&mut self, kind: NodeKind) -> Result<NodeId, Halt> {
        if self.gp.nodes.len() >= self.budget.max_nodes {
            return Err(self.error(
                ErrorClass::GroundingLimit,
                "tablog::ground::node_budget",
                format!("the ground program exceeds {} nodes", self.budget.max_nodes),
            ));
        }
        let id = NodeId(self.gp.nodes.len() as u32);
        self.gp.nodes.push(Node {
            kind,
            bodies: Vec::new(),
            certain: false,
        });
        Ok(id)
    }

    /// Sorts and deduplicates `lits` in place; false if it holds a literal and its negation.
    fn normalise(lits: &mut Vec<Lit>) -> bool {
        lits.sort_unstable();
        lits.dedup();
        !lits.windows(2).any(|w| w[0].node() == w[1].node())
    }

    /// The id of a normalised body; allocates only for a body not seen before.
    fn intern_body(&mut self, lits: &[Lit]) -> u32 {
        if let Some(&b) = self.body_ids.get(lits) {
            return b;
        }
        let id = self.gp.bodies.len() as u32;
        let boxed: Box<[Lit]> = lits.into();
        self.gp.bodies.push(boxed.clone());
        self.body_ids.insert(boxed, id);
        id
    }

    /// A node that is certainly true (for `query(\+ A)` when `A` has no answers).
    pub fn certain_node(&mut self) -> Result<NodeId, Halt> {
        let n = self.new_node(NodeKind::Aux)?;
        let b = self.intern_body(&[]);
        let node = &mut self.gp.nodes[n.0 as usize];
        node.bodies.push(b);
        node.certain = true;
        Ok(n)
    }

    /// The node of a ground (or variant) atom, created on first use.
    pub fn atom_node(&mut self, key: KeyId) -> Result<NodeId, Halt> {
        if let Some(&n) = self.atom_node.get(&key) {
            return Ok(n);
        }
        let n = self.new_node(NodeKind::Atom(key))?;
        self.atom_node.insert(key, n);
        Ok(n)
    }

    fn add_body(&mut self, node: NodeId, lits: &[Lit]) {
        if self.gp.nodes[node.0 as usize].certain {
            return;
        }
        let mut scratch = std::mem::take(&mut self.body_scratch);
        scratch.clear();
        scratch.extend_from_slice(lits);
        let consistent = Self::normalise(&mut scratch);
        let b = consistent.then(|| self.intern_body(&scratch));
        self.body_scratch = scratch;
        let Some(b) = b else { return };
        if self.node_bodies.insert((node, b)) {
            let n = &mut self.gp.nodes[node.0 as usize];
            if self.gp.bodies[b as usize].is_empty() {
                n.certain = true;
                n.bodies.clear();
            }
            n.bodies.push(b);
            self.changes += 1;
        }
    }

    fn table_for(&mut self, goal: TermRef, pred: PredKey) -> Result<u32, Halt> {
        let key = self.keys.encode(&self.heap, goal);
        if let Some(&t) = self.table_of.get(&key) {
            return Ok(t);
        }
        if self.tables.len() >= self.budget.max_tables {
            return Err(self.error(
                ErrorClass::GroundingLimit,
                "tablog::ground::table_budget",
                format!(
                    "more than {} distinct calls: the program may generate infinitely many terms",
                    self.budget.max_tables
                ),
            ));
        }
        let t = self.tables.len() as u32;
        self.tables.push(Table {
            key,
            pred,
            state: TableState::Incomplete { dfn: u32::MAX },
            answers: Vec::new(),
            answer_set: FxHashSet::default(),
        });
        self.table_of.insert(key, t);
        Ok(t)
    }

    fn unknown_predicate(&self, pred: PredKey) -> Halt {
        let name = self.name(pred.name).to_string();
        let mut d = Diagnostic::new(
            ErrorClass::UnknownClause,
            "tablog::ground::unknown_predicate",
            format!("no clauses found for '{}/{}'", name, pred.arity),
        )
        .at(self.here(), format!("calls {}/{}", name, pred.arity));
        let similar = self.prog.similar_to(&name, pred);
        d = if similar.is_empty() {
            d.help("define the predicate, declare it `:- dynamic name/arity.`, or use `:- unknown(fail).`")
        } else {
            let names: Vec<String> = similar
                .iter()
                .map(|k| format!("{}/{}", self.name(k.name), k.arity))
                .collect();
            d.help(format!("did you mean {}?", names.join(" or ")))
        };
        Halt::Error(Box::new(d))
    }

    /// Calls a user predicate through its table.
    fn call_user(&mut self, goal: TermRef, pred: PredKey, k: Cont) -> Res {
        if !self.prog.is_defined(pred) && !self.asserted.contains_key(&pred) {
            if self.prog.unknown_fail {
                return Ok(());
            }
            return Err(self.unknown_predicate(pred));
        }
        if self.untabled.is_some() && !self.prog.negated.contains(&pred) {
            return self.call_untabled(goal, pred, k);
        }
        let t = self.table_for(goal, pred)?;
        self.ensure_evaluated(t)?;
        if self.prog.negated.contains(&pred) {
            // Each answer holds only where none of the predicate's negative clauses fires.
            let neg = self.interner.intern("$neg");
            return self.consume(goal, t, &mut |e: &mut Engine| {
                let blocked = e.heap.compound(neg, &[goal]);
                e.negation(blocked, k)
            });
        }
        self.consume(goal, t, k)
    }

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

    fn call_untabled(&mut self, goal: TermRef, pred: PredKey, k: Cont) -> Res {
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
            if self.heap.unify(goal, base + clause.head) {
                self.clause_stack.push(cid);
                result = match clause.body {
                    None => k(self),
                    Some(b) => self.solve(base + b, k),
                };
                self.clause_stack.pop();
            }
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

    fn consume(&mut self, goal: TermRef, t: u32, k: Cont) -> Res {
        let n = self.tables[t as usize].answers.len();
        let ground_goal = self.heap.is_ground(goal);
        for i in 0..n {
            let (ans, node) = self.tables[t as usize].answers[i];
            let m = self.heap.mark();
            let ok = ground_goal || {
                let a = self.keys.decode(ans, &mut self.heap);
                self.heap.unify(goal, a)
            };
            let r = if ok {
                if self.gp.nodes[node.0 as usize].certain {
                    k(self)
                } else {
                    self.with_lit(Lit::pos(node), k)
                }
            } else {
                Ok(())
            };
            self.heap.undo(m);
            r?;
        }
        Ok(())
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
            for &m in &self.scc_stack[dfn as usize..] {
                let table = &mut self.tables[m as usize];
                table.state = TableState::Complete;
                table.answer_set = FxHashSet::default();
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
            self.steps |= 0xFFF;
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

    fn run_clauses(&mut self, t: u32) -> Res {
        let (key, pred) = {
            let table = &self.tables[t as usize];
            (table.key, table.pred)
        };
        let call_arg = self.keys.first_arg(key);
        let prog = self.prog;
        let m0 = self.heap.mark();
        let goal = self.keys.decode(key, &mut self.heap);
        let indexed = call_arg.and_then(|a| index::candidates(prog, pred, a));
        for &cid in indexed.as_deref().unwrap_or(prog.clauses_of(pred)) {
            let clause = &prog.clauses[cid as usize];
            if let (Some(a), Some(b)) = (call_arg, clause.first_arg) {
                if a != b {
                    continue;
                }
            }
            if self.retracted.contains(&cid) {
                continue;
            }
            let m = self.heap.mark();
            let base = self.heap.instantiate(&clause.template, clause.nvars);
            let head = base + clause.head;
            if self.heap.unify(goal, head) {
                self.clause_stack.push(cid);
                self.clause_frames.push((key, base));
                let lit_base = self.lits.len();
                let r = match clause.body {
                    // The fact's own instance: equal to the goal, but for a quote-carrying atom
                    // it names the answer as ProbLog's table lookup does (`'ann'`).
                    None => self.add_answer(t, head, lit_base),
                    Some(b) => self.solve(base + b, &mut |e: &mut Engine| {
                        e.add_answer(t, goal, lit_base)
                    }),
                };
                self.clause_stack.pop();
                self.clause_frames.pop();
                if let Err(e) = r {
                    self.heap.undo(m0);
                    return Err(e);
                }
            }
            self.heap.undo(m);
        }
        let lit_base = self.lits.len();
        let r = self.run_asserted(goal, pred, &mut |e: &mut Engine| {
            e.add_answer(t, goal, lit_base)
        });
        self.heap.undo(m0);
        r
    }

    fn add_answer(&mut self, t: u32, goal: TermRef, lit_base: usize) -> Res {
        // A derivation that needs a literal and its negation is no derivation (ProbLog's
        // conjunction of `a` and `\+ a` is false), so it adds no answer either.
        let mut scratch = std::mem::take(&mut self.body_scratch);
        scratch.clear();
        scratch.extend_from_slice(&self.lits[lit_base..]);
        let consistent = Self::normalise(&mut scratch);
        self.body_scratch = scratch;
        if !consistent {
            return Ok(());
        }
        let ans = self.keys.encode(&self.heap, goal);
        let node = self.atom_node(ans)?;
        let lits = std::mem::take(&mut self.lits);
        self.add_body(node, &lits[lit_base..]);
        self.lits = lits;
        let table = &mut self.tables[t as usize];
        if table.answer_set.insert(ans) {
            table.answers.push((ans, node));
            self.changes += 1;
        }
        Ok(())
    }

    /// Grounds a call at top level and returns its answers (ground atom key, node).
    pub fn answers_of(&mut self, goal: TermRef) -> Result<Vec<(KeyId, NodeId)>, Halt> {
        let (f, n, _) = match self.heap.functor_of(goal) {
            Some(x) => x,
            None => {
                let shown = self.show(goal);
                return Err(self.error(
                    ErrorClass::CallModeError,
                    "tablog::ground::not_callable",
                    format!("`{shown}` is not callable"),
                ));
            }
        };
        let pred = PredKey { name: f, arity: n };
        if self.prog.negated.contains(&pred) {
            return self.filtered_answers(goal);
        }
        if self.builtin(pred).is_some() || matches!(f, sym::COMMA | sym::SEMI | sym::NOT_PROVABLE) {
            // Builtin or control construct as a query: solve it and record each instance.
            let mut out = Vec::new();
            self.all_solutions(goal, &mut |e, lits| {
                let key = e.keys.encode(&e.heap, goal);
                let node = e.atom_node(key)?;
                e.add_body(node, lits);
                out.push((key, node));
                Ok(())
            })?;
            out.sort();
            out.dedup();
            return Ok(out);
        }
        if !self.prog.is_defined(pred) && !self.asserted.contains_key(&pred) {
            if self.prog.unknown_fail {
                return Ok(Vec::new());
            }
            return Err(self.unknown_predicate(pred));
        }
        let t = self.table_for(goal, pred)?;
        self.ensure_evaluated(t)?;
        Ok(self.tables[t as usize].answers.clone())
    }
}
