//! The REPL's query cache: (typed goal or `:dt` / `:map`, evidence, actions) → the ground
//! program and the compiled circuit that answered it, kept until a change of the program can
//! reach them.
//!
//! Input: the ground program and circuit of every answered `?- Goal.` together with the
//! predicate names its grounding may have read ([`Deps`], a static over-approximation
//! computed from the program); then the program changes the REPL commits.
//! Output: on a repeated query, the kept ground program and circuit (only the evaluation
//! sweep runs again), unless a committed change added a clause to a predicate in its deps;
//! on a query repeated after new `:evidence`, the entry kept under the older evidence
//! ([`QueryCache::take_prefix`]), into whose circuit the REPL conjoins the new evidence.
//!
//! **Why this is exact.** Grounding is goal-directed: the engine reads the clauses of a
//! predicate only when a goal with its name is called, and a goal is built only from symbols
//! that occur in the clauses already read (or in the query and evidence). [`Deps`] is the
//! closure of that relation over names: starting from the query helper, `query`, `evidence`,
//! `'$neg'` (negative heads), it adds every atom, functor and string symbol of every clause
//! of every predicate so named, whatever its arity. A clause added to a predicate outside
//! the closure is therefore never read by this query's grounding, so the ground program, the
//! circuit and the answers are exactly those of a fresh run. Builtins that make names from
//! text (`atom_concat/3`, `atom_codes/2`, `term_to_atom/2`, ...) or enumerate the whole
//! program (`clause/2` with an unbound head) make the closure "everything"; the tabletop's
//! `tt_*` builtins read `scene_object/4` and `scene_option/2`. A change that is not a new
//! clause (a `dynamic` declaration, `:- unknown(fail)`, a reload) forgets every entry.

use rustc_hash::{FxHashMap, FxHashSet};
use tablog_core::circuit::Circuit;
use tablog_core::ground::ground_program::GroundProgram;
use tablog_core::ir::program::Program;
use tablog_core::ir::symbol::Sym;
use tablog_core::ir::term::Cell;

/// Entries kept at most (the oldest is dropped first).
const CAPACITY: usize = 32;

/// Names that can turn text into a predicate name, or read every clause: a query that may
/// call them depends on the whole program.
const WILDCARDS: &[&str] = &[
    "atom_codes",
    "atom_chars",
    "atom_number",
    "atom_concat",
    "char_code",
    "term_to_atom",
    "$concat",
    "$join",
    "$str2lst",
    "clause",
];

/// The predicate names a cached grounding may have read: the committed predicates it
/// reached (their symbols are in [`Summaries`]), and the names in the clauses only its copy
/// has (the helper, the evidence, the roots).
#[derive(Debug, Default)]
pub struct Deps {
    /// The whole program.
    all: bool,
    reached: FxHashSet<Sym>,
    names: FxHashSet<String>,
}

/// The symbols in the clauses of one predicate name (all arities) of the committed program.
#[derive(Debug, Default)]
struct Summary {
    syms: FxHashSet<Sym>,
    /// One of them is in [`WILDCARDS`].
    wildcard: bool,
    /// One of them is a `tt_*` builtin (which reads the scene facts).
    tabletop: bool,
}

/// [`Summary`] of every predicate name of the committed program, kept up to date
/// incrementally: clauses are only ever appended to a committed program.
#[derive(Debug, Default)]
struct Summaries {
    clauses: usize,
    of: FxHashMap<Sym, Summary>,
}

const SCENE: [&str; 2] = ["scene_object", "scene_option"];

impl Summaries {
    fn sync(&mut self, prog: &Program) {
        if prog.clauses.len() < self.clauses {
            *self = Summaries::default();
        }
        for clause in &prog.clauses[self.clauses..] {
            let (Cell::Functor(head, _) | Cell::Atom(head)) =
                clause.template.cells[clause.head as usize]
            else {
                continue;
            };
            let summary = self.of.entry(head).or_default();
            for cell in &clause.template.cells {
                if let Cell::Atom(t) | Cell::Str(t) | Cell::Functor(t, _) = *cell {
                    if summary.syms.insert(t) {
                        let name = prog.interner.name(t);
                        summary.wildcard |= WILDCARDS.contains(&name);
                        summary.tabletop |= name.starts_with("tt_");
                    }
                }
            }
        }
        self.clauses = prog.clauses.len();
    }

    /// The closure over names from `roots` and the clauses only `copy` has (`copy` is the
    /// committed program `committed` with clauses appended and names interned).
    fn deps(&mut self, committed: &Program, copy: &Program, roots: &[&str]) -> Deps {
        self.sync(committed);
        let base = committed.interner.len() as u32;
        let mut deps = Deps::default();
        let mut stack: Vec<Sym> = Vec::new();
        let mut implicit: Vec<&str> = roots.to_vec();
        implicit.push("$neg");
        for clause in &copy.clauses[committed.clauses.len().min(copy.clauses.len())..] {
            for cell in &clause.template.cells {
                if let Cell::Atom(t) | Cell::Str(t) | Cell::Functor(t, _) = *cell {
                    let name = copy.interner.name(t);
                    if WILDCARDS.contains(&name) {
                        return Deps {
                            all: true,
                            ..Deps::default()
                        };
                    }
                    if name.starts_with("tt_") {
                        implicit.extend(SCENE);
                    }
                    deps.names.insert(name.to_string());
                    stack.push(t);
                }
            }
        }
        for name in implicit {
            deps.names.insert(name.to_string());
            stack.extend(copy.interner.lookup(name));
        }
        let mut seen: FxHashSet<Sym> = FxHashSet::default();
        while let Some(s) = stack.pop() {
            if s.0 >= base || !seen.insert(s) {
                continue;
            }
            let Some(summary) = self.of.get(&s) else {
                continue;
            };
            deps.reached.insert(s);
            if summary.wildcard {
                return Deps {
                    all: true,
                    ..Deps::default()
                };
            }
            if summary.tabletop {
                for name in SCENE {
                    deps.names.insert(name.to_string());
                    stack.extend(committed.interner.lookup(name));
                }
            }
            stack.extend(
                summary
                    .syms
                    .iter()
                    .copied()
                    .filter(|t| !seen.contains(t) && self.of.contains_key(t)),
            );
        }
        deps
    }

    /// Whether the predicate named `name` (`sym` in the committed interner) is in the
    /// closure `deps`. The summaries of the reached predicates are those of when `deps` was
    /// made: a reached predicate that gained a clause since would have forgotten the entry.
    fn reaches(&self, deps: &Deps, name: &str, sym: Sym) -> bool {
        deps.all
            || deps.names.contains(name)
            || deps.reached.contains(&sym)
            || deps
                .reached
                .iter()
                .any(|r| self.of.get(r).is_some_and(|s| s.syms.contains(&sym)))
    }
}

/// What a query is cached under: the typed input, the `:evidence` atoms and the `:do`
/// actions (everything the throw-away copy adds to the committed program).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Key {
    /// `query` (`input` is the typed `?- Goal.`), `dt` or `map` (`input` is empty).
    pub kind: &'static str,
    pub input: String,
    pub evidence: Vec<(String, bool)>,
    pub actions: Vec<String>,
}

/// One answered query.
pub struct Entry {
    pub gp: GroundProgram,
    pub circuit: Circuit<'static>,
    /// Text printed by `write/1` and friends while grounding (printed again on reuse).
    pub output: String,
    /// The goal's named variables.
    pub vars: Vec<String>,
    /// The goal has no variables (only then may newer evidence be conjoined into it).
    pub ground: bool,
    pub deps: Deps,
}

/// The kept entries and how often they served.
pub struct QueryCache {
    /// Off: every query grounds and compiles afresh (tests compare both ways).
    pub enabled: bool,
    entries: Vec<(Key, Entry)>,
    /// Queries answered from an entry.
    pub hits: usize,
    /// Queries answered from an entry kept under fewer `:evidence` atoms, the new ones
    /// conjoined into its circuit (see `query::with_more_evidence`).
    pub extended: usize,
    /// Entries forgotten because a change could reach them.
    pub invalidated: usize,
    summaries: Summaries,
}

impl Default for QueryCache {
    fn default() -> Self {
        QueryCache {
            enabled: true,
            entries: Vec::new(),
            hits: 0,
            extended: 0,
            invalidated: 0,
            summaries: Summaries::default(),
        }
    }
}

impl QueryCache {
    /// An empty cache, on or off.
    pub fn new(enabled: bool) -> QueryCache {
        QueryCache {
            enabled,
            ..QueryCache::default()
        }
    }

    pub fn get(&mut self, key: &Key) -> Option<&Entry> {
        if !self.enabled {
            return None;
        }
        let entry = self
            .entries
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, e)| e)?;
        self.hits += 1;
        Some(entry)
    }

    /// Takes out the entry of the same input and actions whose evidence is the longest
    /// proper prefix of `key`'s: the query answered before the newest `:evidence` atoms.
    pub fn take_prefix(&mut self, key: &Key) -> Option<(Key, Entry)> {
        if !self.enabled {
            return None;
        }
        let i = self
            .entries
            .iter()
            .enumerate()
            .filter(|(_, (k, _))| {
                k.kind == key.kind
                    && k.input == key.input
                    && k.actions == key.actions
                    && k.evidence.len() < key.evidence.len()
                    && key.evidence.starts_with(&k.evidence)
            })
            .max_by_key(|(_, (k, _))| k.evidence.len())
            .map(|(i, _)| i)?;
        Some(self.entries.remove(i))
    }

    pub fn insert(&mut self, key: Key, entry: Entry) {
        if !self.enabled {
            return;
        }
        self.entries.retain(|(k, _)| *k != key);
        if self.entries.len() == CAPACITY {
            self.entries.remove(0);
        }
        self.entries.push((key, entry));
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Forgets every entry (an option change).
    pub fn clear(&mut self) {
        self.invalidated += self.entries.len();
        self.entries.clear();
    }

    /// Forgets every entry and the program (`:reload`, `:clear`: a new committed program).
    pub fn reset(&mut self) {
        self.clear();
        self.summaries = Summaries::default();
    }

    /// The [`Deps`] of a query answered on `copy`, a copy of `committed` with the query's
    /// clauses appended; `roots` are the names the grounder starts from.
    pub fn deps(&mut self, committed: &Program, copy: &Program, roots: &[&str]) -> Deps {
        self.summaries.deps(committed, copy, roots)
    }

    /// `new` is about to replace `old` as the committed program: forgets the entries whose
    /// deps contain a predicate that gained clauses, or all of them when anything other
    /// than clauses changed.
    pub fn committing(&mut self, old: &Program, new: &Program) {
        if self.entries.is_empty() {
            return;
        }
        let same_rest = old.dynamic == new.dynamic
            && old.negated == new.negated
            && old.unknown_fail == new.unknown_fail
            && old.quoted_aliases == new.quoted_aliases
            && new.clauses.len() >= old.clauses.len();
        if !same_rest {
            self.reset();
            return;
        }
        let first_new = old.clauses.len() as u32;
        let changed: Vec<(String, Sym)> = new
            .preds
            .iter()
            .filter(|(_, p)| p.clauses.last().is_some_and(|&c| c >= first_new))
            .map(|(k, _)| (new.interner.name(k.name).to_string(), k.name))
            .collect();
        let before = self.entries.len();
        let summaries = &self.summaries;
        self.entries.retain(|(_, e)| {
            !changed
                .iter()
                .any(|(name, sym)| summaries.reaches(&e.deps, name, *sym))
        });
        self.invalidated += before - self.entries.len();
    }
}
