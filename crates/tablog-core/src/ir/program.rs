//! The lowered program: clause templates indexed by predicate, plus the sources of every
//! probabilistic choice (for diagnostics and for tasks that need to know which clause a
//! choice came from).

use super::symbol::{Interner, Sym};
use super::term::{Cell, PredKey, Template};
use crate::source::Span;
use rustc_hash::{FxHashMap, FxHashSet};
use std::sync::{Arc, OnceLock};

pub type ClauseId = u32;

/// First-argument index key of a clause head (or of a call).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArgKey {
    Atom(Sym),
    Int(i64),
    Float(u64),
    Str(Sym),
    Functor(Sym, u32),
}

impl ArgKey {
    pub fn of(cell: Cell, cells: &[Cell]) -> Option<ArgKey> {
        match cell {
            Cell::Atom(s) => Some(ArgKey::Atom(s)),
            Cell::Int(i) => Some(ArgKey::Int(i)),
            Cell::Float(f) => Some(ArgKey::Float(f.to_bits())),
            Cell::Str(s) => Some(ArgKey::Str(s)),
            Cell::Functor(f, n) => Some(ArgKey::Functor(f, n)),
            Cell::Ref(i) => match cells.get(i as usize) {
                Some(Cell::Functor(f, n)) => Some(ArgKey::Functor(*f, *n)),
                _ => None,
            },
            Cell::Var(_) => None,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Clause {
    pub template: Template,
    pub head: u32,
    pub body: Option<u32>,
    pub nvars: u32,
    pub span: Span,
    /// First-argument key of the head, `None` if the head's first argument is a variable.
    pub first_arg: Option<ArgKey>,
    /// The source span of each body subterm that can run as a goal, by the template index of
    /// its root cell (ascending): grounding errors point at the goal that raised them.
    pub goal_spans: Vec<(u32, Span)>,
}

impl Clause {
    /// The span of the head's argument `k` (from 0), where the clause keeps it (the requests
    /// `query/1`, `evidence/1,2`, `utility/2`).
    pub fn head_argument_span(&self, k: u32) -> Option<Span> {
        let slot = self.head + 1 + k;
        match self.template.cells.get(slot as usize)? {
            crate::ir::term::Cell::Ref(h) => self.span_at(*h),
            _ => self.span_at(slot),
        }
    }

    /// The span of the subterm whose root cell is at template index `at`, if kept.
    pub fn span_at(&self, at: u32) -> Option<Span> {
        let i = self
            .goal_spans
            .binary_search_by_key(&at, |&(a, _)| a)
            .ok()?;
        Some(self.goal_spans[i].1)
    }
}

/// What kind of choice a `'$choice'/4` goal creates.
#[derive(Clone, Debug, PartialEq)]
pub enum ChoiceKind {
    /// A probabilistic fact, clause or annotated disjunction with given probabilities.
    Probabilistic,
    /// `t(...)::` learnable parameters (their start values are in the probability list).
    Tunable,
    /// `?::` decision facts.
    Decision,
}

/// The source clause of a group of choices (one per probabilistic clause or AD).
#[derive(Clone, Debug)]
pub struct ChoiceSource {
    pub kind: ChoiceKind,
    pub span: Span,
    /// Span of each annotated head, in order.
    pub heads: Vec<Span>,
    /// Positions in the choice's variable list of the variables that must be ground when the
    /// choice is made: all but those that occur only inside `\+`, `not/1` or a collecting
    /// goal, which ProbLog's grounding never binds (it checks the others).
    pub must_be_ground: Vec<u32>,
    /// The names of the choice's variable list, in order (head, annotation, then body
    /// variables), so a ground instance's bindings can be read back (learning keys a
    /// `t(_, I)` parameter by `I`, which may occur only in the body).
    pub var_names: Vec<String>,
}

#[derive(Clone, Debug, Default)]
pub struct Predicate {
    pub clauses: Vec<ClauseId>,
    /// Where the predicate is first defined or declared.
    pub span: Option<Span>,
    /// The first-argument index of `clauses`, built by the grounder at the first call that
    /// needs it (`ground/engine/index.rs`). The cell is shared by every clone of the program
    /// with this clause list (so the REPL's throw-away copies build it for the committed
    /// program too); adding a clause starts a new, empty cell.
    pub index: Arc<OnceLock<ArgIndex>>,
}

/// The clauses of one predicate by the key of their head's first argument.
#[derive(Debug, Default)]
pub struct ArgIndex {
    pub by_key: FxHashMap<ArgKey, Vec<ClauseId>>,
    /// Clauses whose head matches every key (a variable first argument), in order.
    pub open: Vec<ClauseId>,
}

#[derive(Clone, Debug, Default)]
pub struct Program {
    pub interner: Interner,
    /// Shared with every clone (the REPL clones the program for each input): a clone copies
    /// one pointer per clause, never the clause terms.
    pub clauses: Vec<Arc<Clause>>,
    pub preds: FxHashMap<PredKey, Predicate>,
    /// Predicates declared `dynamic` (no clauses is not an error).
    pub dynamic: FxHashSet<PredKey>,
    /// Shared with every clone, as the clauses are.
    pub choices: Vec<Arc<ChoiceSource>>,
    /// Predicates with negative-head clauses (`p::\+a :- b.`, stored as clauses of `'$neg'/1`).
    pub negated: FxHashSet<PredKey>,
    /// `:- unknown(fail).`: calls to undefined predicates fail instead of raising UnknownClause.
    pub unknown_fail: bool,
    /// Atoms whose names carry their quotes (`'ann'`, the text cells of `csv_load/2`) → the
    /// plain atom they unify with (`ann`), as ProbLog's table lookups match them.
    pub quoted_aliases: FxHashMap<Sym, Sym>,
    /// Databases opened by `sqlite_load/1,2`, by the index their predicates' clauses name
    /// (`'$db_rows'(Index, Table, Row)`).
    pub databases: Vec<std::sync::Arc<dyn crate::loader::Database>>,
}

impl Program {
    pub fn new() -> Program {
        Program::default()
    }

    pub fn add_clause(&mut self, key: PredKey, clause: Clause) -> ClauseId {
        let id = self.clauses.len() as ClauseId;
        let span = clause.span;
        self.clauses.push(Arc::new(clause));
        let pred = self.preds.entry(key).or_default();
        pred.clauses.push(id);
        pred.index = Arc::default();
        pred.span.get_or_insert(span);
        id
    }

    pub fn is_defined(&self, key: PredKey) -> bool {
        self.preds.contains_key(&key) || self.dynamic.contains(&key) || self.negated.contains(&key)
    }

    pub fn clauses_of(&self, key: PredKey) -> &[ClauseId] {
        self.preds.get(&key).map_or(&[], |p| &p.clauses)
    }

    /// Defined predicates with the same name (for "did you mean" help on unknown calls).
    pub fn similar_predicates(&self, key: PredKey) -> Vec<PredKey> {
        self.similar_to(self.interner.name(key.name), key)
    }

    /// As [`Program::similar_predicates`], for a name that may have been created after
    /// lowering (its `Sym` is then unknown to this program's interner).
    pub fn similar_to(&self, target: &str, key: PredKey) -> Vec<PredKey> {
        let mut out: Vec<PredKey> = self
            .preds
            .keys()
            .copied()
            .filter(|k| {
                (k.name == key.name && k.arity != key.arity)
                    || (k.arity == key.arity
                        && edit_distance(self.interner.name(k.name), target) <= 2)
            })
            .filter(|k| *k != key)
            .collect();
        out.sort_by(|a, b| {
            (self.interner.name(a.name), a.arity).cmp(&(self.interner.name(b.name), b.arity))
        });
        out.truncate(3);
        out
    }
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let cost = usize::from(ca != *cb);
            cur.push((prev[j] + cost).min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}
