//! The engine's term heap: a growable array of [`Cell`]s with a binding trail, plus the
//! canonical encoding that turns a heap term into a hashable key (variables numbered by first
//! occurrence, so two terms get the same key exactly when they are variants).

use crate::ir::symbol::Sym;
use crate::ir::term::{Cell, Template};
use crate::term::Term;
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
    /// Argument slots still to fill while a key is decoded (see `decode_cell`).
    decode_slots: Vec<u32>,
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

    pub fn deref(&self, mut i: TermRef) -> TermRef {
        loop {
            match self.cells[i as usize] {
                Cell::Ref(j) if j != i => i = j,
                _ => return i,
            }
        }
    }

    pub fn cell(&self, i: TermRef) -> Cell {
        self.cells[i as usize]
    }

    pub fn new_var(&mut self) -> TermRef {
        let i = self.cells.len() as u32;
        self.cells.push(Cell::Ref(i));
        i
    }

    pub fn is_var(&self, i: TermRef) -> bool {
        let d = self.deref(i);
        self.cells[d as usize] == Cell::Ref(d)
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
        match self.cells[d as usize] {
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
        match self.cells[d as usize] {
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
            if matches!(self.cells[target as usize], Cell::Functor(..))
                && self.occurs_in(var, target)
            {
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
            match self.cells[d as usize] {
                Cell::Ref(_) if d == var => {
                    found = true;
                    break;
                }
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

    fn unify_shallow(&mut self, a: TermRef, b: TermRef, depth: u32) -> bool {
        let a = self.deref(a);
        let b = self.deref(b);
        if a == b {
            return true;
        }
        match (self.cells[a as usize], self.cells[b as usize]) {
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
                self.cells[a as usize] = self.cells[b as usize];
                self.trail.push(a);
                true
            }
            (Cell::Atom(_) | Cell::Int(_), Cell::Ref(y)) if y == b => {
                self.cells[b as usize] = self.cells[a as usize];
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
        match (self.cells[a as usize], self.cells[b as usize]) {
            (Cell::Ref(x), _) if x == a => {
                // Bind the younger variable to the older one to keep chains short.
                if matches!(self.cells[b as usize], Cell::Ref(y) if y == b) && b > a {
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
        let ca = self.cells[a as usize];
        let cb = self.cells[b as usize];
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
        let n = match self.cells[root as usize] {
            Cell::Ref(_) => return false,
            Cell::Functor(_, n) => n,
            _ => return true,
        };
        let mut stack: Vec<TermRef> = Vec::new();
        for k in 1..=n {
            let d = self.deref(root + k);
            match self.cells[d as usize] {
                Cell::Ref(_) => return false,
                Cell::Functor(..) => stack.push(d),
                _ => {}
            }
        }
        while let Some(x) = stack.pop() {
            let d = self.deref(x);
            match self.cells[d as usize] {
                Cell::Ref(_) => return false,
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
            match self.cells[cur as usize] {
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

// Key encoding tags.
const T_VAR: u32 = 0;
const T_ATOM: u32 = 1;
const T_INT: u32 = 2;
const T_FLOAT: u32 = 3;
const T_STR: u32 = 4;
const T_FUNCTOR: u32 = 5;

/// Identifier of an interned encoded term.
pub type KeyId = u32;

/// Interned canonical encodings of terms (variant keys and ground atoms).
#[derive(Default)]
pub struct KeyStore {
    map: FxHashMap<Box<[u32]>, KeyId>,
    keys: Vec<Box<[u32]>>,
    scratch: Vec<u32>,
    /// Numbers of the variables met by the encoding under way, by heap address: a short
    /// list searched in order, then a hash map once a term has many variables.
    var_seen: Vec<(u32, u32)>,
    var_numbers: FxHashMap<u32, u32>,
    /// Pending terms of the encoding under way (no recursion on term depth).
    pending: Vec<TermRef>,
}

/// Variables an encoding numbers by a linear search before it switches to a hash map.
const FEW_VARS: usize = 16;

impl KeyStore {
    pub fn len(&self) -> usize {
        self.keys.len()
    }

    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    pub fn words(&self, k: KeyId) -> &[u32] {
        &self.keys[k as usize]
    }

    /// Interns the variant encoding of heap term `t`.
    pub fn encode(&mut self, heap: &Heap, t: TermRef) -> KeyId {
        self.scratch.clear();
        self.var_seen.clear();
        self.encode_into(heap, t);
        self.intern_scratch()
    }

    /// A copy of heap term `t` with fresh variables (`copy_term/2`), built without interning
    /// its encoding.
    pub fn copy_fresh(&mut self, heap: &mut Heap, t: TermRef) -> TermRef {
        self.scratch.clear();
        self.var_seen.clear();
        self.encode_into(heap, t);
        let words = std::mem::take(&mut self.scratch);
        let mut vars = Vec::new();
        let root = match decode_cell(&words, &mut 0, heap, &mut vars) {
            Cell::Ref(r) => r,
            c => heap.push(c),
        };
        self.scratch = words;
        root
    }

    /// Interns the encoding of a sequence of terms (used for choice-group identities).
    pub fn encode_seq(&mut self, heap: &Heap, prefix: u32, ts: &[TermRef]) -> KeyId {
        self.scratch.clear();
        self.var_seen.clear();
        self.scratch.push(prefix);
        for &t in ts {
            self.encode_into(heap, t);
        }
        self.intern_scratch()
    }

    /// Interns an encoding taken from another store (same interner).
    pub fn intern_words(&mut self, words: &[u32]) -> KeyId {
        self.scratch.clear();
        self.scratch.extend_from_slice(words);
        self.intern_scratch()
    }

    fn intern_scratch(&mut self) -> KeyId {
        if let Some(&k) = self.map.get(self.scratch.as_slice()) {
            return k;
        }
        let k = self.keys.len() as KeyId;
        let boxed: Box<[u32]> = self.scratch.as_slice().into();
        self.keys.push(boxed.clone());
        self.map.insert(boxed, k);
        k
    }

    /// The number of variable `v` in the encoding under way (numbered by first occurrence).
    #[inline]
    fn var_number(&mut self, v: u32) -> u32 {
        if self.var_seen.len() < FEW_VARS {
            if let Some(&(_, n)) = self.var_seen.iter().find(|(x, _)| *x == v) {
                return n;
            }
            let n = self.var_seen.len() as u32;
            self.var_seen.push((v, n));
            if self.var_seen.len() == FEW_VARS {
                self.var_numbers.clear();
                self.var_numbers.extend(self.var_seen.iter().copied());
            }
            return n;
        }
        let next = self.var_numbers.len() as u32;
        *self.var_numbers.entry(v).or_insert(next)
    }

    /// Appends the encoding of `t` to the scratch buffer: preorder, arguments left to right.
    /// Recursive for shallow terms; below [`RECURSION_DEPTH`] it goes on with an explicit stack.
    fn encode_into(&mut self, heap: &Heap, t: TermRef) {
        self.encode_shallow(heap, t, 0)
    }

    fn encode_shallow(&mut self, heap: &Heap, t: TermRef, depth: u32) {
        let d = heap.deref(t);
        match heap.cells[d as usize] {
            Cell::Functor(f, n) => {
                if depth >= RECURSION_DEPTH {
                    return self.encode_deep(heap, d);
                }
                self.scratch.extend([T_FUNCTOR, f.0, n]);
                for k in 1..=n {
                    self.encode_shallow(heap, d + k, depth + 1);
                }
            }
            c => self.encode_cell(d, c),
        }
    }

    /// The words of one non-compound cell at address `d`.
    #[inline(always)]
    fn encode_cell(&mut self, d: TermRef, c: Cell) {
        match c {
            Cell::Ref(_) | Cell::Var(_) => {
                let n = self.var_number(d);
                self.scratch.extend([T_VAR, n]);
            }
            Cell::Atom(a) => self.scratch.extend([T_ATOM, a.0]),
            Cell::Int(i) => {
                self.scratch
                    .extend([T_INT, i as u64 as u32, ((i as u64) >> 32) as u32])
            }
            Cell::Float(x) => {
                let b = x.to_bits();
                self.scratch.extend([T_FLOAT, b as u32, (b >> 32) as u32]);
            }
            Cell::Str(s) => self.scratch.extend([T_STR, s.0]),
            Cell::Functor(..) => unreachable!("compound cells are encoded by the walk"),
        }
    }

    /// [`KeyStore::encode_into`] with an explicit stack of pending terms.
    fn encode_deep(&mut self, heap: &Heap, t: TermRef) {
        let mut pending = std::mem::take(&mut self.pending);
        pending.clear();
        pending.push(t);
        while let Some(t) = pending.pop() {
            let d = heap.deref(t);
            match heap.cells[d as usize] {
                Cell::Functor(f, n) => {
                    self.scratch.extend([T_FUNCTOR, f.0, n]);
                    pending.extend((1..=n).rev().map(|k| d + k));
                }
                c => self.encode_cell(d, c),
            }
        }
        self.pending = pending;
    }

    /// Number of distinct variables in a key.
    pub fn var_count(&self, k: KeyId) -> u32 {
        let w = &self.keys[k as usize];
        let (mut i, mut n) = (0, 0);
        while i < w.len() {
            match w[i] {
                T_VAR => {
                    n = n.max(w[i + 1] + 1);
                    i += 2
                }
                T_ATOM | T_STR => i += 2,
                _ => i += 3,
            }
        }
        n
    }

    /// True if the key has no variables.
    pub fn is_ground(&self, k: KeyId) -> bool {
        let w = &self.keys[k as usize];
        let mut i = 0;
        while i < w.len() {
            match w[i] {
                T_VAR => return false,
                T_ATOM | T_STR => i += 2,
                T_INT | T_FLOAT => i += 3,
                _ => i += 3,
            }
        }
        true
    }

    /// Rebuilds key `k` on the heap with fresh variables; returns its root.
    pub fn decode(&self, k: KeyId, heap: &mut Heap) -> TermRef {
        let words = &self.keys[k as usize];
        let mut vars: Vec<TermRef> = Vec::new();
        let mut pos = 0;
        let cell = decode_cell(words, &mut pos, heap, &mut vars);
        match cell {
            Cell::Ref(r) => r,
            c => heap.push(c),
        }
    }

    /// Prints an encoded term as ProbLog would.
    pub fn show(&self, k: KeyId, interner: &crate::ir::symbol::Interner) -> String {
        let mut heap = Heap::default();
        let root = self.decode(k, &mut heap);
        crate::ir::pretty::TermPrinter {
            cells: &heap.cells,
            interner,
        }
        .to_string(root)
    }

    /// The owned term of key `k`; the variable numbered `n` (by first occurrence, from 0)
    /// is named `var_name(n)`.
    pub fn term(
        &self,
        k: KeyId,
        interner: &crate::ir::symbol::Interner,
        var_name: &dyn Fn(u32) -> String,
    ) -> Term {
        let mut pos = 0;
        decode_term(&self.keys[k as usize], &mut pos, interner, var_name)
    }

    /// The key of a ground `term`, if it is interned (`None` also for a term with variables
    /// or with a name the interner has never seen).
    pub fn find(&self, term: &Term, interner: &crate::ir::symbol::Interner) -> Option<KeyId> {
        fn encode(t: &Term, interner: &crate::ir::symbol::Interner, out: &mut Vec<u32>) -> bool {
            let sym = |name: &str| interner.lookup(name).map(|s| s.0);
            match t {
                Term::Var(_) => return false,
                Term::Atom(a) => match sym(a) {
                    Some(s) => out.extend([T_ATOM, s]),
                    None => return false,
                },
                Term::Str(a) => match sym(a) {
                    Some(s) => out.extend([T_STR, s]),
                    None => return false,
                },
                Term::Int(i) => out.extend([T_INT, *i as u64 as u32, ((*i as u64) >> 32) as u32]),
                Term::Float(x) => {
                    let b = x.to_bits();
                    out.extend([T_FLOAT, b as u32, (b >> 32) as u32]);
                }
                Term::Compound(f, args) => {
                    let Some(s) = sym(f) else { return false };
                    out.extend([T_FUNCTOR, s, args.len() as u32]);
                    return args.iter().all(|a| encode(a, interner, out));
                }
            }
            true
        }
        let mut words = Vec::new();
        if !encode(term, interner, &mut words) {
            return None;
        }
        self.map.get(words.as_slice()).copied()
    }

    /// First-argument index key of an encoded call, if its first argument is bound.
    pub fn first_arg(&self, k: KeyId) -> Option<crate::ir::program::ArgKey> {
        use crate::ir::program::ArgKey;
        let w = &self.keys[k as usize];
        if w[0] != T_FUNCTOR || w.len() < 4 {
            return None;
        }
        let a = &w[3..];
        Some(match a[0] {
            T_ATOM => ArgKey::Atom(Sym(a[1])),
            T_INT => ArgKey::Int((a[1] as u64 | ((a[2] as u64) << 32)) as i64),
            T_FLOAT => ArgKey::Float(a[1] as u64 | ((a[2] as u64) << 32)),
            T_STR => ArgKey::Str(Sym(a[1])),
            T_FUNCTOR => ArgKey::Functor(Sym(a[1]), a[2]),
            _ => return None,
        })
    }
}

fn decode_term(
    words: &[u32],
    pos: &mut usize,
    interner: &crate::ir::symbol::Interner,
    var_name: &dyn Fn(u32) -> String,
) -> Term {
    let tag = words[*pos];
    let wide = |at: usize| words[at] as u64 | ((words[at + 1] as u64) << 32);
    match tag {
        T_VAR => {
            *pos += 2;
            Term::Var(var_name(words[*pos - 1]))
        }
        T_ATOM => {
            *pos += 2;
            Term::Atom(interner.name(Sym(words[*pos - 1])).to_string())
        }
        T_STR => {
            *pos += 2;
            Term::Str(interner.name(Sym(words[*pos - 1])).to_string())
        }
        T_INT => {
            *pos += 3;
            Term::Int(wide(*pos - 2) as i64)
        }
        T_FLOAT => {
            *pos += 3;
            Term::Float(f64::from_bits(wide(*pos - 2)))
        }
        _ => {
            let name = interner.name(Sym(words[*pos + 1])).to_string();
            let n = words[*pos + 2];
            *pos += 3;
            let args = (0..n)
                .map(|_| decode_term(words, pos, interner, var_name))
                .collect();
            Term::compound(name, args)
        }
    }
}

/// Rebuilds the encoded term at `pos` on the heap; returns the cell for its root: atomic, a
/// fresh variable's `Ref` or a compound's `Ref`. Recursive for shallow terms, it goes on with
/// an explicit stack ([`decode_deep`]) below [`RECURSION_DEPTH`].
fn decode_cell(words: &[u32], pos: &mut usize, heap: &mut Heap, vars: &mut Vec<TermRef>) -> Cell {
    decode_shallow(words, pos, heap, vars, 0)
}

fn decode_shallow(
    words: &[u32],
    pos: &mut usize,
    heap: &mut Heap,
    vars: &mut Vec<TermRef>,
    depth: u32,
) -> Cell {
    let wide = |at: usize| words[at] as u64 | ((words[at + 1] as u64) << 32);
    match words[*pos] {
        T_VAR => {
            let n = words[*pos + 1] as usize;
            *pos += 2;
            if n < vars.len() {
                Cell::Ref(vars[n])
            } else {
                let v = heap.new_var();
                vars.push(v);
                Cell::Ref(v)
            }
        }
        T_ATOM => {
            *pos += 2;
            Cell::Atom(Sym(words[*pos - 1]))
        }
        T_STR => {
            *pos += 2;
            Cell::Str(Sym(words[*pos - 1]))
        }
        T_INT => {
            *pos += 3;
            Cell::Int(wide(*pos - 2) as i64)
        }
        T_FLOAT => {
            *pos += 3;
            Cell::Float(f64::from_bits(wide(*pos - 2)))
        }
        _ if depth >= RECURSION_DEPTH => decode_deep(words, pos, heap, vars),
        _ => {
            let f = Sym(words[*pos + 1]);
            let n = words[*pos + 2];
            *pos += 3;
            let h = heap.push(Cell::Functor(f, n));
            for _ in 0..n {
                heap.cells.push(Cell::Int(0));
            }
            for k in 1..=n {
                let c = decode_shallow(words, pos, heap, vars, depth + 1);
                // A fresh variable decoded directly into its slot would point elsewhere; keep Ref.
                heap.cells[(h + k) as usize] = c;
            }
            Cell::Ref(h)
        }
    }
}

/// [`decode_cell`] with an explicit stack of the argument slots still to fill.
fn decode_deep(words: &[u32], pos: &mut usize, heap: &mut Heap, vars: &mut Vec<TermRef>) -> Cell {
    const ROOT: u32 = u32::MAX;
    let mut slots = std::mem::take(&mut heap.decode_slots);
    slots.clear();
    slots.push(ROOT);
    let mut root = Cell::Int(0);
    while let Some(slot) = slots.pop() {
        let wide = |at: usize| words[at] as u64 | ((words[at + 1] as u64) << 32);
        let cell = match words[*pos] {
            T_VAR => {
                let n = words[*pos + 1] as usize;
                *pos += 2;
                if n < vars.len() {
                    Cell::Ref(vars[n])
                } else {
                    let v = heap.new_var();
                    vars.push(v);
                    Cell::Ref(v)
                }
            }
            T_ATOM => {
                *pos += 2;
                Cell::Atom(Sym(words[*pos - 1]))
            }
            T_STR => {
                *pos += 2;
                Cell::Str(Sym(words[*pos - 1]))
            }
            T_INT => {
                *pos += 3;
                Cell::Int(wide(*pos - 2) as i64)
            }
            T_FLOAT => {
                *pos += 3;
                Cell::Float(f64::from_bits(wide(*pos - 2)))
            }
            _ => {
                let f = Sym(words[*pos + 1]);
                let n = words[*pos + 2];
                *pos += 3;
                let h = heap.push(Cell::Functor(f, n));
                for _ in 0..n {
                    heap.cells.push(Cell::Int(0));
                }
                slots.extend((1..=n).rev().map(|k| h + k));
                // A fresh variable decoded directly into its slot would point elsewhere; keep Ref.
                Cell::Ref(h)
            }
        };
        if slot == ROOT {
            root = cell;
        } else {
            heap.cells[slot as usize] = cell;
        }
    }
    heap.decode_slots = slots;
    root
}
