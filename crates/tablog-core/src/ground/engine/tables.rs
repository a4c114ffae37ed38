//! Variant tables: one per distinct call (up to variable renaming) of a user predicate, with
//! its answers so far. A call finds or creates its table, has it evaluated (see
//! [`completion`](super::completion)), and consumes its answers; evaluating a table runs the
//! predicate's clauses once and adds each derivation to its answer's node.

use super::answer_index::{unpacked_arg, PackedAnswers};
use super::semi_naive::{BodyShape, SemiFrame};
use super::{index, Cont, Engine, Halt, Res};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::{Lit, NodeId, NodeKind};
use crate::ground::heap::{KeyId, TermRef};
use crate::ir::symbol::sym;
use crate::ir::term::{Cell, PredKey};
use rustc_hash::FxHashMap;

/// Where a table is in its evaluation: `dfn` is its position on the completion stack
/// (`u32::MAX` before its evaluation starts).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum TableState {
    Incomplete { dfn: u32 },
    Complete,
}

/// The table of one call variant: its answers in order of discovery, each with its atom's node.
pub(super) struct Table {
    pub(super) key: KeyId,
    pub(super) pred: PredKey,
    pub(super) state: TableState,
    pub(super) answers: Vec<(KeyId, NodeId)>,
    /// Per answer: the run clock's tick when it was added (non-decreasing; see
    /// [`semi_naive`](super::semi_naive)) in the low 31 bits, and in the top bit whether it is
    /// certain (has an empty body), as its node says: read here instead of from the node, far
    /// away in a large ground program. One list, not two: each growing list of each running
    /// table fragments the allocator's memory.
    pub(super) stamps: Vec<u32>,
    /// The tick of the table's latest clause run (`u32::MAX` before the first).
    pub(super) last_run: u32,
    /// Set when the table completes: the node each answer's consumers use, equal to its own
    /// but shared with every equal complete node (see [`Engine::canonicalise`]).
    pub(super) canonical: Vec<NodeId>,
    /// Set with `canonical`: the literal each answer's consumers use, its canonical node's or,
    /// for an answer whose one derivation is one literal, that literal.
    pub(super) consumed: Vec<Lit>,
    /// Each answer's position in `answers` by its key, for deduplication (dropped when the
    /// table completes: only a running table gains answers).
    pub(super) answer_index: FxHashMap<KeyId, u32>,
    /// The same for the answers that pack into a `u64`, which are only here, with every
    /// answer's packing (see [`answer_index`](super::answer_index)).
    pub(super) packed: PackedAnswers,
}

/// The top bit of an answer's stamp: the answer is certain.
const CERTAIN: u32 = 1 << 31;

impl Table {
    /// Answer `i`: its key and the node that stands for it (its canonical node once the
    /// table is complete, its own before).
    fn answer(&self, i: usize) -> (KeyId, NodeId) {
        let (key, node) = self.answers[i];
        (key, self.canonical.get(i).copied().unwrap_or(node))
    }

    /// Answer `i` as a consumer uses it: its key and literal.
    fn consumed(&self, i: usize) -> (KeyId, Lit) {
        let (key, node) = self.answers[i];
        (key, self.consumed.get(i).copied().unwrap_or(Lit::pos(node)))
    }
}

impl Engine<'_> {
    fn table_for(&mut self, goal: TermRef, pred: PredKey) -> Result<u32, Halt> {
        let key = self.keys.encode(&self.heap, goal);
        // A long call (a list argument) costs its length in the budgets' step count.
        self.charge(self.keys.key_len(key) as u64 / 16)?;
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
            stamps: Vec::new(),
            last_run: u32::MAX,
            canonical: Vec::new(),
            consumed: Vec::new(),
            answer_index: FxHashMap::default(),
            packed: PackedAnswers::default(),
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
        let library = crate::stdlib::library_defining(&name, pred.arity as usize);
        d = if let Some(library) = library {
            d.help(format!(
                "{name}/{} is in library({library}): add `:- use_module(library({library})).`",
                pred.arity
            ))
        } else if similar.is_empty() {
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
    pub(super) fn call_user(&mut self, goal: TermRef, pred: PredKey, k: Cont) -> Res {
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
        self.record_call(t);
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

    fn consume(&mut self, goal: TermRef, t: u32, k: Cont) -> Res {
        let n = self.tables[t as usize].answers.len();
        let ground_goal = self.heap.is_ground(goal);
        // The goal's functor cell and arity, for unifying with packed answers.
        let g = self.heap.deref(goal);
        let goal_args = match self.heap.cell(g) {
            Cell::Functor(_, arity @ 1..=3) => Some((g, arity)),
            _ => None,
        };
        // In a semi-naive re-run, the answers this clause's derivation takes are old or new;
        // at its last call a derivation that has taken only old ones needs only new ones.
        let frame = self.semi_frame_here();
        let (first, old_before) = match frame {
            Some(f) => {
                let sf = &self.semi[f];
                let stamps = &self.tables[t as usize].stamps;
                let old_before = sf.old_before;
                let first = if sf.fresh == 0 && goal.checked_sub(sf.base) == Some(sf.last_call) {
                    stamps.partition_point(|&s| s & !CERTAIN < old_before)
                } else {
                    0
                };
                (first, old_before)
            }
            None => (0, 0),
        };
        for i in first..n {
            let (ans, lit) = self.tables[t as usize].consumed(i);
            let stamp = self.tables[t as usize].stamps[i];
            let fresh = frame.is_some() && stamp & !CERTAIN >= old_before;
            let m = self.heap.mark();
            let ok = ground_goal
                || match (self.tables[t as usize].packed.all(), goal_args) {
                    (Some(packed), Some((g, arity))) => (0..arity).all(|k| {
                        let arg = unpacked_arg(packed[i], arity, k);
                        self.heap.unify_atomic(g + 1 + k, arg)
                    }),
                    _ => {
                        let a = self.keys.decode(ans, &mut self.heap);
                        self.heap.unify(goal, a)
                    }
                };
            // A long answer (a list) costs its size in the budgets' step count.
            let r = if let Err(e) = self.charge(1).and_then(|_| self.charge_growth(m, 16)) {
                Err(e)
            } else if ok {
                if let (true, Some(f)) = (fresh, frame) {
                    self.semi[f].fresh += 1;
                }
                let certain = stamp & CERTAIN != 0
                    || self.gp.nodes[lit.node().0 as usize].certain && !lit.is_neg();
                let r = if certain {
                    k(self)
                } else {
                    self.with_lit(lit, k)
                };
                if let (true, Some(f)) = (fresh, frame) {
                    self.semi[f].fresh -= 1;
                }
                r
            } else {
                Ok(())
            };
            self.heap.undo(m);
            r?;
        }
        Ok(())
    }

    pub(super) fn run_clauses(&mut self, t: u32) -> Res {
        self.enter_table(t);
        if self.run_clock + 1 >= CERTAIN {
            // Stamps have 31 bits: past them, re-runs stay correct by being naive.
            self.naive_reruns = true;
        } else {
            self.run_clock += 1;
        }
        let previous = std::mem::replace(&mut self.tables[t as usize].last_run, self.run_clock);
        let r = self.run_table_clauses(t, previous);
        self.leave_table();
        r
    }

    /// Runs the clauses of table `t`; `previous` is the tick of its previous run, if any
    /// (`u32::MAX` if none), which makes this run semi-naive.
    fn run_table_clauses(&mut self, t: u32, previous: u32) -> Res {
        let (key, pred) = {
            let table = &self.tables[t as usize];
            (table.key, table.pred)
        };
        let call_arg = self.keys.first_arg(key);
        let prog = self.prog;
        let m0 = self.heap.mark();
        let goal = self.keys.decode(key, &mut self.heap);
        if let Err(e) = self.charge_growth(m0, 16) {
            self.heap.undo(m0);
            return Err(e);
        }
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
            let unified = self.heap.unify(goal, head);
            if self.heap.occurs_violation {
                // Blame the clause whose head would have made the cycle (as ProbLog does).
                self.enter_clause(cid, base);
                let r = self.occurs_check();
                self.leave_clause();
                self.heap.undo(m0);
                return r;
            }
            let shape = if previous != u32::MAX && !self.naive_reruns && unified {
                self.body_shape(cid)
            } else {
                BodyShape::Opaque
            };
            let fact_rerun = clause.body.is_none() && shape != BodyShape::Opaque;
            if unified && !fact_rerun {
                // (A fact re-run adds nothing: its one answer is the first run's.)
                self.enter_clause(cid, base);
                self.clause_frames.push((key, base));
                let semi = if let BodyShape::Simple { last_call } = shape {
                    self.semi.push(SemiFrame {
                        table: t,
                        depth: self.clause_stack.len(),
                        base,
                        last_call,
                        old_before: previous,
                        fresh: 0,
                    });
                    true
                } else {
                    false
                };
                let lit_base = self.lits.len();
                let r = match clause.body {
                    // The fact's own instance: equal to the goal, but for a quote-carrying atom
                    // it names the answer as ProbLog's table lookup does (`'ann'`).
                    None => self.add_answer(t, head, lit_base),
                    Some(b) => self.solve(base + b, &mut |e: &mut Engine| {
                        e.add_answer(t, goal, lit_base)
                    }),
                };
                if semi {
                    self.semi.pop();
                }
                self.leave_clause();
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

    /// Gives each answer of a table that has just completed its canonical literal: an answer
    /// whose one derivation is one literal is that literal (so `p :- q.` and `\+ p, q` is
    /// no derivation, as for ProbLog, whose formula has no node for `p`), and answers
    /// (of any table) or disjunction nodes with the same derivations are one node. Each table keeps its own
    /// answer nodes, since with `==`, `var/1` or `\+` on unbound arguments the same atom can
    /// have other derivations in another call; this sharing gives back what equal derivations
    /// have in common (a derivation that needs `t(1)` from one call and `\+ t(1)` from another
    /// is none, and equal subcircuits are compiled once).
    pub(super) fn canonicalise(&mut self, t: u32) {
        let answers = std::mem::take(&mut self.tables[t as usize].answers);
        let (mut canonical, mut consumed): (Vec<NodeId>, Vec<Lit>) =
            answers.iter().map(|&(_, n)| self.canonical_lit(n)).unzip();
        let table = &mut self.tables[t as usize];
        if let ([(key, _)], [node]) = (&answers[..], &canonical[..]) {
            if *key == table.key {
                self.gp.ground_calls.insert(*key, *node);
            }
        }
        // Where every answer stands for itself (a deterministic table), the lists stay empty:
        // `Table::answer` and `Table::consumed` read a missing entry as the answer's own node.
        let identity = answers
            .iter()
            .zip(canonical.iter().zip(&consumed))
            .all(|(&(_, n), (&c, &l))| c == n && l == Lit::pos(n));
        if identity {
            canonical = Vec::new();
            consumed = Vec::new();
        }
        table.consumed = consumed;
        table.answers = answers;
        table.canonical = canonical;
    }

    /// An answer's canonical node (for the queries and the evidence, whose targets are atom
    /// nodes) and the literal its consumers use.
    fn canonical_lit(&mut self, node: NodeId) -> (NodeId, Lit) {
        let n = &self.gp.nodes[node.0 as usize];
        if n.certain {
            return (node, Lit::pos(node));
        }
        let alias = match n.bodies[..] {
            [body] => match self.gp.bodies[body as usize][..] {
                [only] => Some(self.resolve_alias(only)),
                _ => None,
            },
            _ => None,
        };
        let mut ids = n.bodies.to_vec();
        ids.sort_unstable();
        let canonical = *self.aux_nodes.entry(ids).or_insert(node);
        match alias {
            // Not a choice leaf: the atom a probabilistic fact defines keeps its node, so
            // that exports print `0.3::b.` and bodies name `b`.
            Some(lit)
                if lit.node() != node
                    && !self.gp.nodes[lit.node().0 as usize].certain
                    && !matches!(
                        self.gp.nodes[lit.node().0 as usize].kind,
                        NodeKind::Choice { .. }
                    ) =>
            {
                self.aliases.insert(node, lit);
                self.aliases.insert(canonical, lit);
                (canonical, lit)
            }
            _ => (canonical, Lit::pos(canonical)),
        }
    }

    /// `l` with an aliased node replaced by the literal that stands for it.
    fn resolve_alias(&self, l: Lit) -> Lit {
        match self.aliases.get(&l.node()) {
            Some(&a) if l.is_neg() => a.negate(),
            Some(&a) => a,
            None => l,
        }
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
        if let Some(f) = self.semi_frame_here() {
            if self.semi[f].table == t && self.semi[f].fresh == 0 {
                // Every answer this derivation took is older than the previous run, which
                // recorded it (see `semi_naive`).
                return self.charge(1);
            }
        }
        let packed = self.packed_answer(goal);
        let known = match packed {
            Some(p) => self.tables[t as usize].packed.find(p),
            None => None,
        };
        let (i, node) = if let Some(i) = known {
            self.charge(1)?;
            if self.tables[t as usize].stamps[i as usize] & CERTAIN != 0 {
                // A certain answer takes no more bodies (and its node is not read: on a
                // large deterministic closure that read missed the cache every time).
                return Ok(());
            }
            (i, self.tables[t as usize].answers[i as usize].1)
        } else {
            let ans = self.keys.encode(&self.heap, goal);
            // At least one step per answer: a fixpoint that only adds short answers still
            // reaches the budgets' checks (the memory budget was overshot by 75% on
            // closure_3200).
            self.charge(1 + self.keys.key_len(ans) as u64 / 16)?;
            self.answer_node(t, ans, packed)?
        };
        let lits = std::mem::take(&mut self.lits);
        self.add_body(node, &lits[lit_base..]);
        if lits.len() == lit_base {
            self.tables[t as usize].stamps[i as usize] |= CERTAIN;
        }
        self.lits = lits;
        Ok(())
    }

    /// The node of answer `ans` of table `t` (`packed`: its packing, which the table does not
    /// know yet), added to the table if it is new.
    fn answer_node(
        &mut self,
        t: u32,
        ans: KeyId,
        packed: Option<u64>,
    ) -> Result<(u32, NodeId), Halt> {
        let known = match packed {
            Some(_) => None,
            None => self.tables[t as usize].answer_index.get(&ans).copied(),
        };
        Ok(match known {
            Some(i) => (i, self.tables[t as usize].answers[i as usize].1),
            None => {
                let node = self.new_node(NodeKind::Atom(ans))?;
                let table = &mut self.tables[t as usize];
                let i = table.answers.len() as u32;
                if packed.is_none() {
                    table.answer_index.insert(ans, i);
                }
                table.packed.push(packed);
                table.answers.push((ans, node));
                table.stamps.push(self.run_clock & !CERTAIN);
                self.changes += 1;
                (i, node)
            }
        })
    }

    /// Grounds a call at top level and returns its answers (ground atom key, node).
    pub fn answers_of(&mut self, goal: TermRef) -> Result<Vec<(KeyId, NodeId)>, Halt> {
        let answers = self.answers_of_goal(goal)?;
        self.occurs_check()?;
        Ok(answers)
    }

    fn answers_of_goal(&mut self, goal: TermRef) -> Result<Vec<(KeyId, NodeId)>, Halt> {
        self.last_table = None;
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
        let control = matches!(
            f,
            sym::COMMA | sym::SEMI | sym::NOT_PROVABLE | sym::TRUE | sym::FAIL | sym::FALSE
        );
        if self.builtin(pred).is_some() || control {
            // Builtin or control construct as a query: solve it and record each instance.
            let mut out = Vec::new();
            self.all_solutions(goal, &mut |e, lits| {
                let key = e.keys.encode(&e.heap, goal);
                let node = e.query_atom_node(key)?;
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
        self.last_table = Some(t);
        self.record_call(t);
        self.ensure_evaluated(t)?;
        // An answer equal to one found before (the evidence's, say) is reported by that node,
        // so what the evidence fixed about it holds for the query too.
        let table = &self.tables[t as usize];
        Ok((0..table.answers.len()).map(|i| table.answer(i)).collect())
    }
}
