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
//!
//! This file holds the engine's state and its common services (errors, budgets, the body
//! stack); the parts of the search live in submodules:
//! - [`control`]: [`Engine::solve`], the dispatcher of control constructs, and solution
//!   collection;
//! - [`tables`]: variant tables, calls of user predicates, clause runs and answers;
//! - [`answer_index`]: a running table's lookup of the answers it has;
//! - [`completion`]: the completion stack and the fixpoint of an SCC;
//! - [`semi_naive`]: what an SCC member's re-run may skip;
//! - [`nodes`]: the ground program's nodes and interned bodies;
//! - [`choice`]: the probabilistic choice `'$choice'/5`;
//! - [`proofs`]: disjunction nodes, proofs expanded for `findall/3`, if-then-else, answers of
//!   predicates with negative heads;
//! - [`untabled`]: `findall/3`'s untabled proof enumeration;
//! - [`database`]: `assertz/1` and `retract/1` while grounding;
//! - [`index`]: first-argument indexing of clauses;
//! - [`budget`]: the budgets (steps, time, memory, interrupt) and their checks.

mod answer_index;
pub mod arith;
mod budget;
pub use budget::peak_resident_bytes;
pub mod call_graph;
mod choice;
mod completion;
mod control;
mod database;
mod index;
mod nodes;
mod proofs;
pub mod registry;
mod semi_naive;
mod tables;
mod untabled;

use super::ground_program::{GroundProgram, Lit, NodeId};
use super::heap::{Heap, KeyId, KeyStore, TermRef};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::pretty::TermPrinter;
use crate::ir::program::{ClauseId, Program};
use crate::ir::symbol::{Interner, Sym};
use crate::ir::term::PredKey;
use crate::source::Span;
use registry::{Builtin, Builtins};
use rustc_hash::{FxHashMap, FxHashSet};
use std::any::Any;
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use tables::Table;
use untabled::Untabled;

/// Why a search stops early: an error, or a cut-like commit to a first solution.
pub enum Halt {
    Error(Box<Diagnostic>),
    Commit(u32),
}

pub type Res = Result<(), Halt>;
pub type Cont<'c> = &'c mut dyn FnMut(&mut Engine) -> Res;

pub use budget::Budget;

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
    /// The tick of the latest clause run (see [`semi_naive`]).
    run_clock: u32,
    /// The clauses being re-run semi-naively, innermost last.
    semi: Vec<semi_naive::SemiFrame>,
    /// Each clause's [`semi_naive::BodyShape`], by clause id.
    body_shapes: Vec<semi_naive::BodyShape>,
    /// Set by the first `assertz/1` or `retract/1` (or when the run clock runs out): re-runs
    /// are naive from then on.
    pub naive_reruns: bool,
    /// The node of each instance of a builtin query. A table's answers have their own nodes
    /// (see `Table::answers`): as in ProbLog, where `==`, `var/1` or `\+` can make an atom's
    /// derivations depend on the call that found it.
    query_atom_nodes: FxHashMap<KeyId, NodeId>,
    body_ids: FxHashMap<Box<[Lit]>, u32>,
    /// (node, body) pairs already recorded, so rediscovered derivations are dropped cheaply.
    node_bodies: FxHashSet<(NodeId, u32)>,
    /// Scratch buffer for normalising a body without allocating.
    body_scratch: Vec<Lit>,
    aux_nodes: FxHashMap<Vec<u32>, NodeId>,
    /// Complete answers whose one derivation is one literal: that literal stands for them
    /// (ProbLog's formula is the literal itself there).
    aliases: FxHashMap<NodeId, Lit>,
    /// Steps left to [`crate::ground::problog_names`] for this grounding's answer names.
    pub naming_steps: u32,
    group_of: FxHashMap<KeyId, u32>,
    choice_node: FxHashMap<(u32, u32), NodeId>,
    pub lits: Vec<Lit>,
    depth: u32,
    next_tag: u32,
    steps: u64,
    /// The step count at which [`Engine::charge`] next checks the budgets.
    next_check: u64,
    /// When the resident memory was last read (it is read at most every few milliseconds).
    memory_checked: Instant,
    started: Instant,
    pub budget: Budget,
    pub interrupt: Option<&'p AtomicBool>,
    /// The clause being executed (innermost), for error locations.
    pub clause_stack: Vec<ClauseId>,
    /// The heap base of each running clause's instance (beside `clause_stack`).
    pub clause_bases: Vec<u32>,
    /// The goal [`Engine::solve`] dispatched last, which an error raised now blames.
    pub current_goal: TermRef,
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
    /// The tabled call and the heap base of each program clause a table is running (pushed
    /// with `clause_stack` by the table's clause run; untabled enumerations and asserted
    /// clauses push none): how a side-effecting builtin tells its call sites apart (the
    /// tabletop's `tt_act/1`, see `tablog_tabletop::CallSite`).
    pub clause_frames: Vec<(KeyId, TermRef)>,
    /// Per-run state of an extension's builtins (the tabletop keeps its
    /// `tablog_tabletop::Timeline` here), created by the extension's first call and dropped
    /// with the engine.
    pub extension: Option<Box<dyn Any + Send>>,
    /// What each table called and which choices it reached, when asked for (learning).
    pub call_graph: Option<crate::ground::ground_program::CallGraph>,
    /// The table of the last top-level call [`Engine::answers_of`] made.
    pub last_table: Option<u32>,
    /// The values the evidence fixed (by propagation), once the evidence is grounded: a
    /// derivation that needs a literal they make false is cut, as ProbLog's grounder does.
    pub evidence_fixed: Option<FxHashMap<NodeId, bool>>,
}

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
            run_clock: 0,
            semi: Vec::new(),
            body_shapes: Vec::new(),
            naive_reruns: false,
            query_atom_nodes: FxHashMap::default(),
            body_ids: FxHashMap::default(),
            node_bodies: FxHashSet::default(),
            body_scratch: Vec::new(),
            aux_nodes: FxHashMap::default(),
            aliases: FxHashMap::default(),
            naming_steps: crate::ground::problog_names::TOTAL_STEP_BUDGET,
            group_of: FxHashMap::default(),
            choice_node: FxHashMap::default(),
            lits: Vec::new(),
            depth: 0,
            next_tag: 0,
            steps: 0,
            next_check: 0x1000,
            memory_checked: Instant::now(),
            started: Instant::now(),
            budget: Budget::default(),
            interrupt: None,
            clause_stack: Vec::new(),
            clause_bases: Vec::new(),
            current_goal: TermRef::MAX,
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
            call_graph: None,
            last_table: None,
            evidence_fixed: None,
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
            ground: self.heap.ground_cells(),
            interner: &self.interner,
        }
        .to_string(t)
    }

    /// The source location to blame for an error raised now.
    pub fn here(&self) -> Span {
        self.blame().0
    }

    /// Where an error raised now is, with its label: the running goal of the running clause
    /// ("raised by this goal"), else the clause, else the query or directive.
    pub fn blame(&self) -> (Span, &'static str) {
        let clause = self.clause_stack.last().zip(self.clause_bases.last());
        let goal = clause.and_then(|(&c, &base)| {
            let at = self.current_goal.checked_sub(base)?;
            self.prog.clauses[c as usize].span_at(at)
        });
        match goal {
            Some(span) => (span, "raised by this goal"),
            None => (self.clause_span(), "while grounding this clause"),
        }
    }

    /// The running clause (not its goal), else the query or directive.
    pub fn clause_span(&self) -> Span {
        match self.clause_stack.last() {
            Some(&c) => self.prog.clauses[c as usize].span,
            None => self.goal_span,
        }
    }

    /// Enters a clause instance at heap `base` (no goal of it has run yet).
    pub fn enter_clause(&mut self, c: ClauseId, base: u32) {
        self.clause_stack.push(c);
        self.clause_bases.push(base);
        self.current_goal = TermRef::MAX;
    }

    pub fn leave_clause(&mut self) {
        self.clause_stack.pop();
        self.clause_bases.pop();
    }

    pub fn error(&self, class: ErrorClass, code: &'static str, message: String) -> Halt {
        let (span, label) = self.blame();
        Halt::Error(Box::new(
            Diagnostic::new(class, code, message).at(span, label),
        ))
    }

    pub fn fresh_tag(&mut self) -> u32 {
        self.next_tag += 1;
        self.next_tag
    }

    /// ProbLog's `OccursCheck` error if a unification since the last check would have built
    /// a cyclic term.
    pub fn occurs_check(&mut self) -> Res {
        if !self.heap.occurs_violation {
            return Ok(());
        }
        self.heap.occurs_violation = false;
        Err(self.error(
            ErrorClass::OccursCheck,
            "tablog::ground::occurs_check",
            "infinite unification: a variable would be bound to a term that contains it (tablog, like ProbLog, unifies with the occurs check)".into(),
        ))
    }

    /// Runs `k` after pushing literal `l` on the body stack.
    pub fn with_lit(&mut self, l: Lit, k: Cont) -> Res {
        if let Some(fixed) = &self.evidence_fixed {
            if fixed.get(&l.node()) == Some(&l.is_neg()) {
                return Ok(());
            }
        }
        self.lits.push(l);
        let r = k(self);
        self.lits.pop();
        r
    }
}
