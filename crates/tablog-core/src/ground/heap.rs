//! The engine's term heap: a growable array of [`Cell`]s with a binding trail, plus the
//! canonical encoding that turns a heap term into a hashable key (variables numbered by first
//! occurrence, so two terms get the same key exactly when they are variants).

use crate::ir::symbol::Sym;
use crate::ir::term::{Cell, Template, GROUND_BASE};
use rustc_hash::FxHashMap;
use std::cmp::Ordering;

pub type TermRef = u32;

#[derive(Default)]
pub struct Heap {
    pub cells: Vec<Cell>,
    trail: Vec<u32>,
    var_map: Vec<u32>,
    /// Pending pairs of [`Heap::unify`] and pending terms of the term walks (no recursion on
    /// term depth).
    unify_stack: Vec<(TermRef, TermRef)>,
    walk_stack: Vec<TermRef>,
    /// Argument slots still to fill while a key is decoded (see `keys`).
    decode_slots: Vec<u32>,
    /// The persistent ground area (addresses from [`GROUND_BASE`]): shared ground subterms of
    /// keys (`keys::T_GROUND`), each decoded once and never undone, since ground cells never
    /// change. A key decoded again reuses them (a list suffix costs O(1), not its length),
    /// and a term encoded again is recognised without a walk: by key, and by address.
    ground: Vec<Cell>,
    ground_of_key: FxHashMap<u32, TermRef>,
    key_of_ground: FxHashMap<TermRef, u32>,
    /// The key store whose ids those are (`KeyStore::id`; 0 while none is recorded): a term
    /// decoded from another store (`subquery/2`'s engine) goes on the ordinary heap and is
    /// not recorded, since its ids mean other terms.
    ground_owner: u64,
    /// Set when a unification failed because it would have built a cyclic term (the occurs
    /// check); the engine turns it into ProbLog's `OccursCheck` error.
    pub occurs_violation: bool,
    /// Quote-carrying atoms and the plain atoms they unify with (`Program::quoted_aliases`).
    pub aliases: FxHashMap<Sym, Sym>,
}

/// How deep the term walks recurse before they continue with an explicit stack.
const RECURSION_DEPTH: u32 = 256;

/// A backtracking point: heap height and trail height.
#[derive(Clone, Copy)]
pub struct Mark {
    heap: u32,
    trail: u32,
}

impl Mark {
    /// The heap height at this mark.
    pub fn height(self) -> u32 {
        self.heap
    }
}

impl Heap {
    pub fn mark(&self) -> Mark {
        Mark {
            heap: self.cells.len() as u32,
            trail: self.trail.len() as u32,
        }
    }

    /// Undoes every binding made since `m` and drops the cells allocated since.
    pub fn undo(&mut self, m: Mark) {
        while self.trail.len() > m.trail as usize {
            let v = self.trail.pop().expect("non-empty trail");
            self.cells[v as usize] = Cell::Ref(v);
        }
        self.cells.truncate(m.heap as usize);
    }

    /// The cell at address `i`, in the ordinary cells or the persistent ground area. One
    /// comparison on the ordinary path (the bounds check that indexing made anyway): an
    /// address past the ordinary cells is one of the persistent area's.
    #[inline(always)]
    pub fn at(&self, i: TermRef) -> &Cell {
        match self.cells.get(i as usize) {
            Some(c) => c,
            None => self.ground_at(i),
        }
    }

    #[inline(always)]
    fn ground_at(&self, i: TermRef) -> &Cell {
        &self.ground[(i - GROUND_BASE) as usize]
    }

    /// The persistent ground area's cells (for printers).
    pub fn ground_cells(&self) -> &[Cell] {
        &self.ground
    }

    #[inline(always)]
    pub fn deref(&self, mut i: TermRef) -> TermRef {
        loop {
            match self.cells.get(i as usize) {
                Some(&Cell::Ref(j)) if j != i => i = j,
                Some(_) => return i,
                // The persistent area holds no variables: a `Ref` there is an argument slot.
                None => match *self.ground_at(i) {
                    Cell::Ref(j) => i = j,
                    _ => return i,
                },
            }
        }
    }

    pub fn cell(&self, i: TermRef) -> Cell {
        *self.at(i)
    }

    pub fn new_var(&mut self) -> TermRef {
        let i = self.cells.len() as u32;
        self.cells.push(Cell::Ref(i));
        i
    }

    /// True if the compound at `at` is a shared ground term decoded from a key (its cells are
    /// in the persistent ground area).
    #[inline(always)]
    fn is_shared(&self, at: TermRef) -> bool {
        at >= GROUND_BASE
    }

    /// Allocates `f/n` with argument slots to be filled (placeholders); returns its address.
    fn compound_shell(&mut self, f: Sym, n: u32) -> TermRef {
        let h = self.push(Cell::Functor(f, n));
        self.cells
            .extend(std::iter::repeat_n(Cell::Int(0), n as usize));
        h
    }

    /// The persistent cells of shared key `key` of store `store`, if decoded already.
    fn shared_term(&self, store: u64, key: u32) -> Option<TermRef> {
        (self.ground_owner == store)
            .then(|| self.ground_of_key.get(&key).copied())
            .flatten()
    }

    /// The shared key of store `store` whose persistent cells are at `at`, if any.
    #[inline(always)]
    fn shared_key(&self, store: u64, at: TermRef) -> Option<u32> {
        if at < GROUND_BASE || self.ground_owner != store {
            return None;
        }
        self.key_of_ground.get(&at).copied()
    }

    /// Whether shared keys of store `store` may be decoded into the persistent area (the
    /// first store to ask owns it).
    fn owns_ground(&mut self, store: u64) -> bool {
        if self.ground_owner == 0 {
            self.ground_owner = store;
        }
        self.ground_owner == store
    }

    /// Appends cells to the persistent area; the address of the first.
    fn ground_push(&mut self, cells: &[Cell]) -> TermRef {
        let at = GROUND_BASE + self.ground.len() as u32;
        self.ground.extend_from_slice(cells);
        at
    }

    /// Records that the persistent cells at `at` hold shared key `key`.
    fn remember_ground(&mut self, at: TermRef, key: u32) {
        self.ground_of_key.insert(key, at);
        self.key_of_ground.insert(at, key);
    }

    pub fn is_var(&self, i: TermRef) -> bool {
        let d = self.deref(i);
        *self.at(d) == Cell::Ref(d)
    }

    pub fn push(&mut self, c: Cell) -> TermRef {
        self.cells.push(c);
        self.cells.len() as u32 - 1
    }

    /// Allocates `f(args...)` whose arguments are the given heap terms.
    pub fn compound(&mut self, f: Sym, args: &[TermRef]) -> TermRef {
        if args.is_empty() {
            return self.push(Cell::Atom(f));
        }
        let h = self.push(Cell::Functor(f, args.len() as u32));
        for &a in args {
            let c = self.arg_cell(a);
            self.cells.push(c);
        }
        h
    }

    /// The cell to store in an argument slot that should hold term `t`.
    pub fn arg_cell(&self, t: TermRef) -> Cell {
        let d = self.deref(t);
        match *self.at(d) {
            Cell::Functor(..) | Cell::Ref(_) => Cell::Ref(d),
            c => c,
        }
    }

    /// Builds a proper list of the given terms.
    pub fn list(&mut self, items: &[TermRef], tail: Option<TermRef>) -> TermRef {
        let mut acc = match tail {
            Some(t) => t,
            None => self.push(Cell::Atom(crate::ir::symbol::sym::NIL)),
        };
        for &it in items.iter().rev() {
            acc = self.compound(crate::ir::symbol::sym::DOT, &[it, acc]);
        }
        acc
    }

    /// `Some((functor, arity, first_arg_index))` of a callable term.
    pub fn functor_of(&self, t: TermRef) -> Option<(Sym, u32, TermRef)> {
        let d = self.deref(t);
        match *self.at(d) {
            Cell::Atom(a) => Some((a, 0, d + 1)),
            Cell::Functor(f, n) => Some((f, n, d + 1)),
            _ => None,
        }
    }

    /// Binds unbound `var` to `value`, unless `value` is a compound term that contains `var`
    /// (ProbLog's occurs check: such a binding would make a cyclic term).
    fn bind(&mut self, var: TermRef, value: TermRef) -> bool {
        let cell = self.arg_cell(value);
        if let Cell::Ref(target) = cell {
            if matches!(*self.at(target), Cell::Functor(..)) && self.occurs_in(var, target) {
                self.occurs_violation = true;
                return false;
            }
        }
        self.cells[var as usize] = cell;
        self.trail.push(var);
        true
    }

    /// True if unbound variable `var` occurs in the term at `t`. The walk is iterative; past
    /// a few thousand cells it remembers the compound cells it has seen, so a term with
    /// shared subterms is walked in time linear in its cells, not in its paths.
    fn occurs_in(&mut self, var: TermRef, t: TermRef) -> bool {
        const PLAIN_WALK: usize = 4096;
        let mut stack = std::mem::take(&mut self.walk_stack);
        stack.clear();
        stack.push(t);
        let mut steps = 0usize;
        let mut seen: Option<rustc_hash::FxHashSet<TermRef>> = None;
        let mut found = false;
        while let Some(x) = stack.pop() {
            let d = self.deref(x);
            match *self.at(d) {
                Cell::Ref(_) if d == var => {
                    found = true;
                    break;
                }
                // A shared ground term decoded from a key holds no variable.
                Cell::Functor(..) if self.is_shared(d) => {}
                Cell::Functor(_, n) => {
                    steps += 1;
                    if steps > PLAIN_WALK {
                        let seen = seen.get_or_insert_with(Default::default);
                        if !seen.insert(d) {
                            continue;
                        }
                    }
                    stack.extend((1..=n).map(|k| d + k));
                }
                _ => {}
            }
        }
        stack.clear();
        self.walk_stack = stack;
        found
    }

    /// Copies a template into the heap with fresh variables; returns the base offset to add to
    /// template indices.
    pub fn instantiate(&mut self, t: &Template, nvars: u32) -> u32 {
        let base = self.cells.len() as u32;
        self.var_map.clear();
        self.var_map.resize(nvars as usize, u32::MAX);
        for (k, &c) in t.cells.iter().enumerate() {
            let here = base + k as u32;
            let cell = match c {
                Cell::Var(v) => {
                    let slot = &mut self.var_map[v as usize];
                    if *slot == u32::MAX {
                        *slot = here;
                        Cell::Ref(here)
                    } else {
                        Cell::Ref(*slot)
                    }
                }
                Cell::Ref(j) => Cell::Ref(base + j),
                other => other,
            };
            self.cells.push(cell);
        }
        base
    }

    /// Unifies two heap terms; bindings are trailed. With ProbLog's occurs check: a binding
    /// that would make a cyclic term fails the unification and sets
    /// [`Heap::occurs_violation`]. Shallow terms are unified by recursion (fast), terms deeper
    /// than [`RECURSION_DEPTH`] with an explicit stack, so depth costs no call stack.
    pub fn unify(&mut self, a: TermRef, b: TermRef) -> bool {
        self.unify_shallow(a, b, 0)
    }

    /// Unifies term `t` with the atom or integer `c` (a cell that needs no heap space).
    #[inline]
    pub fn unify_atomic(&mut self, t: TermRef, c: Cell) -> bool {
        debug_assert!(matches!(c, Cell::Atom(_) | Cell::Int(_)));
        let d = self.deref(t);
        match *self.at(d) {
            Cell::Ref(x) if x == d => {
                self.cells[d as usize] = c;
                self.trail.push(d);
                true
            }
            other => other == c,
        }
    }

    fn unify_shallow(&mut self, a: TermRef, b: TermRef, depth: u32) -> bool {
        let a = self.deref(a);
        let b = self.deref(b);
        if a == b {
            return true;
        }
        let (Some(&ca), Some(&cb)) = (self.cells.get(a as usize), self.cells.get(b as usize))
        else {
            // A term of the persistent area: the general walk.
            return self.unify_deep(a, b);
        };
        match (ca, cb) {
            (Cell::Functor(f, n), Cell::Functor(g, m)) => {
                if f != g || n != m {
                    return false;
                }
                if depth >= RECURSION_DEPTH {
                    return self.unify_deep(a, b);
                }
                (1..=n).all(|k| self.unify_shallow(a + k, b + k, depth + 1))
            }
            (Cell::Atom(x), Cell::Atom(y)) if x == y => true,
            (Cell::Ref(x), Cell::Atom(_) | Cell::Int(_)) if x == a => {
                self.cells[a as usize] = cb;
                self.trail.push(a);
                true
            }
            (Cell::Atom(_) | Cell::Int(_), Cell::Ref(y)) if y == b => {
                self.cells[b as usize] = ca;
                self.trail.push(b);
                true
            }
            _ => self.unify_step(a, b, &mut Vec::new()),
        }
    }

    /// [`Heap::unify`] with an explicit stack of pending pairs.
    fn unify_deep(&mut self, a: TermRef, b: TermRef) -> bool {
        let mut pending = std::mem::take(&mut self.unify_stack);
        pending.clear();
        pending.push((a, b));
        let mut ok = true;
        while let Some((a, b)) = pending.pop() {
            if !self.unify_step(a, b, &mut pending) {
                ok = false;
                break;
            }
        }
        pending.clear();
        self.unify_stack = pending;
        ok
    }

    /// One pair of a unification: binds, compares atomic cells, or queues the arguments.
    #[inline(always)]
    fn unify_step(
        &mut self,
        a: TermRef,
        b: TermRef,
        pending: &mut Vec<(TermRef, TermRef)>,
    ) -> bool {
        let a = self.deref(a);
        let b = self.deref(b);
        if a == b {
            return true;
        }
        match (*self.at(a), *self.at(b)) {
            (Cell::Ref(x), _) if x == a => {
                // Bind the younger variable to the older one to keep chains short.
                if matches!(*self.at(b), Cell::Ref(y) if y == b) && b > a {
                    self.bind(b, a)
                } else {
                    self.bind(a, b)
                }
            }
            (_, Cell::Ref(y)) if y == b => self.bind(b, a),
            (Cell::Functor(f, n), Cell::Functor(g, m)) => {
                if f != g || n != m {
                    return false;
                }
                // Last argument first out, so a list's spine is walked in order.
                pending.extend((1..=n).rev().map(|k| (a + k, b + k)));
                true
            }
            (Cell::Float(x), Cell::Float(y)) => x.to_bits() == y.to_bits() || x == y,
            (Cell::Atom(x), Cell::Atom(y)) => {
                x == y || self.aliases.get(&x) == Some(&y) || self.aliases.get(&y) == Some(&x)
            }
            (x, y) => x == y,
        }
    }

    /// Standard order of terms: Var < Number < Atom < String < Compound.
    pub fn compare(&self, a: TermRef, b: TermRef, names: &dyn Fn(Sym) -> String) -> Ordering {
        let a = self.deref(a);
        let b = self.deref(b);
        if a == b {
            return Ordering::Equal;
        }
        let ca = *self.at(a);
        let cb = *self.at(b);
        let rank = |c: Cell, i: u32| match c {
            Cell::Ref(x) if x == i => 0,
            Cell::Int(_) | Cell::Float(_) => 1,
            Cell::Atom(_) => 3,
            Cell::Str(_) => 4,
            _ => 5,
        };
        let (ra, rb) = (rank(ca, a), rank(cb, b));
        if ra != rb {
            return ra.cmp(&rb);
        }
        match (ca, cb) {
            (Cell::Ref(_), Cell::Ref(_)) => a.cmp(&b),
            (Cell::Int(x), Cell::Int(y)) => x.cmp(&y),
            (Cell::Int(x), Cell::Float(y)) => (x as f64)
                .partial_cmp(&y)
                .unwrap_or(Ordering::Equal)
                .then(Ordering::Greater),
            (Cell::Float(x), Cell::Int(y)) => x
                .partial_cmp(&(y as f64))
                .unwrap_or(Ordering::Equal)
                .then(Ordering::Less),
            (Cell::Float(x), Cell::Float(y)) => x.total_cmp(&y),
            (Cell::Atom(x), Cell::Atom(y)) | (Cell::Str(x), Cell::Str(y)) => {
                if x == y {
                    Ordering::Equal
                } else {
                    names(x).cmp(&names(y))
                }
            }
            (Cell::Functor(f, n), Cell::Functor(g, m)) => n
                .cmp(&m)
                .then_with(|| {
                    if f == g {
                        Ordering::Equal
                    } else {
                        names(f).cmp(&names(g))
                    }
                })
                .then_with(|| {
                    for k in 1..=n {
                        let o = self.compare(a + k, b + k, names);
                        if o != Ordering::Equal {
                            return o;
                        }
                    }
                    Ordering::Equal
                }),
            _ => Ordering::Equal,
        }
    }

    /// True if the term has no unbound variable (iterative: no recursion on depth).
    pub fn is_ground(&self, t: TermRef) -> bool {
        let root = self.deref(t);
        let n = match *self.at(root) {
            Cell::Ref(_) => return false,
            Cell::Functor(_, n) => n,
            _ => return true,
        };
        let mut stack: Vec<TermRef> = Vec::new();
        for k in 1..=n {
            let d = self.deref(root + k);
            match *self.at(d) {
                Cell::Ref(_) => return false,
                Cell::Functor(..) if !self.is_shared(d) => stack.push(d),
                _ => {}
            }
        }
        while let Some(x) = stack.pop() {
            let d = self.deref(x);
            match *self.at(d) {
                Cell::Ref(_) => return false,
                Cell::Functor(..) if self.is_shared(d) => {}
                Cell::Functor(_, n) => stack.extend((1..=n).map(|k| d + k)),
                _ => {}
            }
        }
        true
    }

    /// Elements of a proper list, or `None` for partial / improper lists.
    pub fn list_items(&self, t: TermRef) -> Option<Vec<TermRef>> {
        let mut out = Vec::new();
        let mut cur = self.deref(t);
        loop {
            match *self.at(cur) {
                Cell::Atom(a) if a == crate::ir::symbol::sym::NIL => return Some(out),
                Cell::Functor(f, 2) if f == crate::ir::symbol::sym::DOT => {
                    out.push(cur + 1);
                    cur = self.deref(cur + 2);
                }
                _ => return None,
            }
        }
    }
}

mod keys;
pub use keys::{KeyId, KeyStore};
