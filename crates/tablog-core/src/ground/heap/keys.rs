//! Interned canonical encodings of terms: heap term → [`KeyId`] (variant keys of calls, ground
//! atoms, answers) and back.
//!
//! A key is a word sequence in preorder: a tag, then the tag's payload (`T_VAR n` numbers
//! variables by first occurrence, so two terms get the same key exactly when they are
//! variants). A ground compound subterm (not the root) whose own encoding is longer than
//! [`SHARED_MIN_WORDS`] is interned as a key of its own and stands in its parent as
//! `T_GROUND id`. Equal ground subterms are therefore stored once however many calls and
//! answers contain them: a list that recursion walks suffix by suffix costs memory linear in
//! its length, not quadratic. The rule depends only on the term, so the encoding stays
//! canonical.

use super::{Heap, TermRef, RECURSION_DEPTH};
use crate::ir::symbol::{Interner, Sym};
use crate::ir::term::Cell;
use crate::ir::term::GROUND_BASE;
use crate::slots::{HashSlots, Probe};
use crate::term::Term;
use rustc_hash::FxHashMap;
use std::hash::Hasher;

// Key encoding tags.
const T_VAR: u32 = 0;
const T_ATOM: u32 = 1;
const T_INT: u32 = 2;
const T_FLOAT: u32 = 3;
const T_STR: u32 = 4;
const T_FUNCTOR: u32 = 5;
/// A shared ground compound: `T_GROUND id`, the words of key `id`.
const T_GROUND: u32 = 6;

/// A ground compound subterm whose encoding is longer than this is stored as a key of its own.
const SHARED_MIN_WORDS: usize = 6;

/// Variables an encoding numbers by a linear search before it switches to a hash map.
const FEW_VARS: usize = 16;

/// Identifier of an interned encoded term.
pub type KeyId = u32;

/// Interned canonical encodings of terms (variant keys and ground atoms).
pub struct KeyStore {
    /// This store's identity (never 0): which store a heap's remembered shared terms belong to.
    id: u64,
    /// Every key's words, one after another (no allocation per key), key `k` from
    /// `starts[k]` to `starts[k + 1]`, and the index that finds a key by its words.
    words: Vec<u32>,
    starts: Vec<u32>,
    /// Key ids by the hash of their words (a probe compares hashes before words; at most
    /// three quarters full: closure_3200's 10 M keys take 128 MiB of slots).
    index: HashSlots,
    scratch: Vec<u32>,
    /// Numbers of the variables met by the encoding under way, by heap address: a short
    /// list searched in order, then a hash map once a term has many variables.
    var_seen: Vec<(u32, u32)>,
    var_numbers: FxHashMap<u32, u32>,
    /// Work of a deep encoding (see [`KeyStore::encode_deep`]).
    pending: Vec<Pending>,
    open: Vec<bool>,
}

impl Default for KeyStore {
    fn default() -> Self {
        static NEXT_ID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        KeyStore {
            id: NEXT_ID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
            words: Vec::new(),
            starts: vec![0],
            index: HashSlots::default(),
            scratch: Vec::new(),
            var_seen: Vec::new(),
            var_numbers: FxHashMap::default(),
            pending: Vec::new(),
            open: Vec::new(),
        }
    }
}

/// One step of [`KeyStore::encode_deep`]: a term to encode, or the end of a compound whose
/// encoding started at a scratch offset (at a depth).
#[derive(Clone, Copy)]
enum Pending {
    Term(TermRef, u32),
    Close(usize, u32),
}

/// Number of words of the item at `i` (tag and payload).
fn item_len(tag: u32) -> usize {
    match tag {
        T_VAR | T_ATOM | T_STR | T_GROUND => 2,
        _ => 3,
    }
}

impl KeyStore {
    /// Number of keys (shared ground subterms included).
    pub fn len(&self) -> usize {
        self.starts.len() - 1
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Words of key `k` itself (a shared subterm counts two).
    pub fn key_len(&self, k: KeyId) -> usize {
        self.key(k).len()
    }

    /// The words of key `k`.
    #[inline]
    fn key(&self, k: KeyId) -> &[u32] {
        &self.words[self.span(k)]
    }

    /// Where the words of key `k` are in `words`.
    #[inline]
    fn span(&self, k: KeyId) -> std::ops::Range<usize> {
        self.starts[k as usize] as usize..self.starts[k as usize + 1] as usize
    }

    /// Interns the variant encoding of heap term `t`.
    pub fn encode(&mut self, heap: &Heap, t: TermRef) -> KeyId {
        self.scratch.clear();
        self.var_seen.clear();
        self.encode_into(heap, t);
        let words = std::mem::take(&mut self.scratch);
        let k = self.intern(&words);
        self.scratch = words;
        k
    }

    /// A copy of heap term `t` with fresh variables (`copy_term/2`); only its shared ground
    /// subterms are interned.
    pub fn copy_fresh(&mut self, heap: &mut Heap, t: TermRef) -> TermRef {
        self.scratch.clear();
        self.var_seen.clear();
        self.encode_into(heap, t);
        let words = std::mem::take(&mut self.scratch);
        let mut vars = Vec::new();
        let root = match self.decode_cell(&words, &mut 0, heap, &mut vars) {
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
        let words = std::mem::take(&mut self.scratch);
        let k = self.intern(&words);
        self.scratch = words;
        k
    }

    fn intern(&mut self, words: &[u32]) -> KeyId {
        let (slot, hash) = match self
            .index
            .probe(hash_words(words), |k| self.key(k) == words)
        {
            Probe::Found(k) => return k,
            Probe::Vacant { slot, hash } => (slot, hash),
        };
        let k = self.len() as KeyId;
        self.words.extend_from_slice(words);
        self.starts.push(self.words.len() as u32);
        self.index.fill(slot, hash, k);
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

    /// Appends the encoding of `t` to the scratch buffer. Recursive for shallow terms; below
    /// [`RECURSION_DEPTH`] it goes on with an explicit stack.
    fn encode_into(&mut self, heap: &Heap, t: TermRef) {
        self.encode_shallow(heap, t, 0);
    }

    /// Encodes `t` at `depth`; true if it is ground.
    fn encode_shallow(&mut self, heap: &Heap, t: TermRef, depth: u32) -> bool {
        let d = heap.deref(t);
        match *heap.at(d) {
            Cell::Functor(f, n) => {
                if self.encode_known(heap, d, depth) {
                    return true;
                }
                if depth >= RECURSION_DEPTH {
                    return self.encode_deep(heap, d, depth);
                }
                let start = self.scratch.len();
                self.scratch.extend([T_FUNCTOR, f.0, n]);
                let mut ground = true;
                for k in 1..=n {
                    ground &= self.encode_shallow(heap, d + k, depth + 1);
                }
                if ground && depth > 0 {
                    self.share(start);
                }
                ground
            }
            c => self.encode_cell(d, c),
        }
    }

    /// If the compound at `d` is a shared ground term decoded from a key (and still on the
    /// heap), appends its encoding without walking it: the reference, or at the root the
    /// key's own words. True if it did.
    #[inline(always)]
    fn encode_known(&mut self, heap: &Heap, d: TermRef, depth: u32) -> bool {
        let Some(id) = heap.shared_key(self.id, d) else {
            return false;
        };
        if depth > 0 {
            self.scratch.extend([T_GROUND, id]);
        } else {
            let span = self.span(id);
            self.scratch.extend_from_slice(&self.words[span]);
        }
        true
    }

    /// Replaces the ground compound encoded from `start` on by a reference to its own key, if
    /// it is long enough to be worth sharing.
    fn share(&mut self, start: usize) {
        if self.scratch.len() - start <= SHARED_MIN_WORDS {
            return;
        }
        let words = std::mem::take(&mut self.scratch);
        let id = self.intern(&words[start..]);
        self.scratch = words;
        self.scratch.truncate(start);
        self.scratch.extend([T_GROUND, id]);
    }

    /// The words of one non-compound cell at address `d`; true if it is not a variable.
    #[inline(always)]
    fn encode_cell(&mut self, d: TermRef, c: Cell) -> bool {
        match c {
            Cell::Ref(_) | Cell::Var(_) => {
                let n = self.var_number(d);
                self.scratch.extend([T_VAR, n]);
                return false;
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
        true
    }

    /// [`KeyStore::encode_shallow`] with an explicit stack: the same words, the same sharing.
    fn encode_deep(&mut self, heap: &Heap, t: TermRef, depth: u32) -> bool {
        let mut pending = std::mem::take(&mut self.pending);
        let mut open = std::mem::take(&mut self.open);
        let (pending_base, open_base) = (pending.len(), open.len());
        pending.push(Pending::Term(t, depth));
        let mut root_ground = true;
        while pending.len() > pending_base {
            match pending.pop().expect("non-empty") {
                Pending::Term(x, dep) => {
                    let d = heap.deref(x);
                    match *heap.at(d) {
                        Cell::Functor(..) if self.encode_known(heap, d, dep) => {}
                        Cell::Functor(f, n) => {
                            let start = self.scratch.len();
                            self.scratch.extend([T_FUNCTOR, f.0, n]);
                            open.push(true);
                            pending.push(Pending::Close(start, dep));
                            pending.extend((1..=n).rev().map(|k| Pending::Term(d + k, dep + 1)));
                        }
                        c => {
                            let ground = self.encode_cell(d, c);
                            match open.len() > open_base {
                                true => *open.last_mut().expect("open") &= ground,
                                false => root_ground = ground,
                            }
                        }
                    }
                }
                Pending::Close(start, dep) => {
                    let ground = open.pop().expect("open compound");
                    if ground && dep > 0 {
                        self.share(start);
                    }
                    match open.len() > open_base {
                        true => *open.last_mut().expect("open") &= ground,
                        false => root_ground = ground,
                    }
                }
            }
        }
        self.pending = pending;
        self.open = open;
        root_ground
    }

    /// The key whose words are `words`, if interned.
    fn lookup(&self, words: &[u32]) -> Option<KeyId> {
        match self
            .index
            .probe(hash_words(words), |k| self.key(k) == words)
        {
            Probe::Found(k) => Some(k),
            Probe::Vacant { .. } => None,
        }
    }

    /// Number of distinct variables in a key.
    pub fn var_count(&self, k: KeyId) -> u32 {
        let w = self.key(k);
        let (mut i, mut n) = (0, 0);
        while i < w.len() {
            if w[i] == T_VAR {
                n = n.max(w[i + 1] + 1);
            }
            i += item_len(w[i]);
        }
        n
    }

    /// True if the key has no variables.
    pub fn is_ground(&self, k: KeyId) -> bool {
        let w = self.key(k);
        let mut i = 0;
        while i < w.len() {
            if w[i] == T_VAR {
                return false;
            }
            i += item_len(w[i]);
        }
        true
    }

    /// Rebuilds key `k` on the heap with fresh variables; returns its root.
    pub fn decode(&self, k: KeyId, heap: &mut Heap) -> TermRef {
        let words = self.key(k);
        let mut vars: Vec<TermRef> = Vec::new();
        let mut pos = 0;
        match self.decode_cell(words, &mut pos, heap, &mut vars) {
            Cell::Ref(r) => r,
            c => heap.push(c),
        }
    }

    /// Prints an encoded term as ProbLog would.
    pub fn show(&self, k: KeyId, interner: &Interner) -> String {
        let mut heap = Heap::default();
        let root = self.decode(k, &mut heap);
        crate::ir::pretty::TermPrinter {
            cells: &heap.cells,
            ground: heap.ground_cells(),
            interner,
        }
        .to_string(root)
    }

    /// The owned term of key `k`; the variable numbered `n` (by first occurrence, from 0)
    /// is named `var_name(n)`.
    pub fn term(&self, k: KeyId, interner: &Interner, var_name: &dyn Fn(u32) -> String) -> Term {
        let mut pos = 0;
        self.decode_term(self.key(k), &mut pos, interner, var_name)
    }

    /// The key of a ground `term`, if it is interned (`None` also for a term with variables
    /// or with a name the interner has never seen).
    pub fn find(&self, term: &Term, interner: &Interner) -> Option<KeyId> {
        let mut words = Vec::new();
        self.encode_term(term, interner, &mut words, true)?;
        self.lookup(&words)
    }

    /// Appends the encoding of a ground owned term (with the sharing rule); `None` if it has a
    /// variable, an unknown name, or a shared subterm that was never interned.
    fn encode_term(
        &self,
        t: &Term,
        interner: &Interner,
        out: &mut Vec<u32>,
        root: bool,
    ) -> Option<()> {
        let sym = |name: &str| interner.lookup_written(name).map(|s| s.0);
        match t {
            Term::Var(_) => return None,
            Term::Atom(a) => out.extend([T_ATOM, sym(a)?]),
            Term::Str(a) => out.extend([T_STR, sym(a)?]),
            Term::Int(i) => out.extend([T_INT, *i as u64 as u32, ((*i as u64) >> 32) as u32]),
            Term::Float(x) => {
                let b = x.to_bits();
                out.extend([T_FLOAT, b as u32, (b >> 32) as u32]);
            }
            Term::Compound(f, args) => {
                let start = out.len();
                out.extend([T_FUNCTOR, sym(f)?, args.len() as u32]);
                for a in args {
                    self.encode_term(a, interner, out, false)?;
                }
                if !root && out.len() - start > SHARED_MIN_WORDS {
                    let id = self.lookup(&out[start..])?;
                    out.truncate(start);
                    out.extend([T_GROUND, id]);
                }
            }
        }
        Some(())
    }

    /// First-argument index key of an encoded call, if its first argument is bound.
    pub fn first_arg(&self, k: KeyId) -> Option<crate::ir::program::ArgKey> {
        use crate::ir::program::ArgKey;
        let w = self.key(k);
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
            T_GROUND => {
                let shared = self.key(a[1]);
                ArgKey::Functor(Sym(shared[1]), shared[2])
            }
            _ => return None,
        })
    }

    fn decode_term(
        &self,
        words: &[u32],
        pos: &mut usize,
        interner: &Interner,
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
                Term::Atom(interner.written_name(Sym(words[*pos - 1])).to_string())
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
            T_GROUND => {
                *pos += 2;
                let shared = self.key(words[*pos - 1]);
                self.decode_term(shared, &mut 0, interner, var_name)
            }
            _ => {
                let name = interner.name(Sym(words[*pos + 1])).to_string();
                let n = words[*pos + 2];
                *pos += 3;
                let args = (0..n)
                    .map(|_| self.decode_term(words, pos, interner, var_name))
                    .collect();
                Term::compound(name, args)
            }
        }
    }

    /// Rebuilds the encoded term at `pos` on the heap; returns the cell for its root: atomic,
    /// a fresh variable's `Ref` or a compound's `Ref`. Recursive for shallow terms, it goes on
    /// with an explicit stack ([`KeyStore::decode_deep`]) below [`RECURSION_DEPTH`].
    fn decode_cell(
        &self,
        words: &[u32],
        pos: &mut usize,
        heap: &mut Heap,
        vars: &mut Vec<TermRef>,
    ) -> Cell {
        self.decode_shallow(words, pos, heap, vars, 0)
    }

    /// The cell of an atomic item at `pos` (or a variable's), advancing `pos`; `None` for a
    /// compound or shared item.
    #[inline(always)]
    fn decode_atomic(
        words: &[u32],
        pos: &mut usize,
        heap: &mut Heap,
        vars: &mut Vec<TermRef>,
    ) -> Option<Cell> {
        let wide = |at: usize| words[at] as u64 | ((words[at + 1] as u64) << 32);
        let cell = match words[*pos] {
            T_VAR => {
                let n = words[*pos + 1] as usize;
                if n < vars.len() {
                    Cell::Ref(vars[n])
                } else {
                    let v = heap.new_var();
                    vars.push(v);
                    Cell::Ref(v)
                }
            }
            T_ATOM => Cell::Atom(Sym(words[*pos + 1])),
            T_STR => Cell::Str(Sym(words[*pos + 1])),
            T_INT => Cell::Int(wide(*pos + 1) as i64),
            T_FLOAT => Cell::Float(f64::from_bits(wide(*pos + 1))),
            _ => return None,
        };
        *pos += item_len(words[*pos]);
        Some(cell)
    }

    /// The persistent cells of shared key `id` (decoded there first if they are not yet,
    /// with the shared keys below it, children first and without recursion); `None` on a
    /// heap whose persistent area belongs to another store.
    fn ground_term(&self, id: KeyId, heap: &mut Heap) -> Option<TermRef> {
        if !heap.owns_ground(self.id) {
            return None;
        }
        if let Some(at) = heap.shared_term(self.id, id) {
            return Some(at);
        }
        let mut stack = vec![(id, false)];
        while let Some((k, children_done)) = stack.pop() {
            if heap.shared_term(self.id, k).is_some() {
                continue;
            }
            if children_done {
                let at = self.persist_one(k, heap);
                heap.remember_ground(at, k);
                continue;
            }
            stack.push((k, true));
            let words = self.key(k);
            let mut i = 0;
            while i < words.len() {
                if words[i] == T_GROUND && heap.shared_term(self.id, words[i + 1]).is_none() {
                    stack.push((words[i + 1], false));
                }
                i += item_len(words[i]);
            }
        }
        heap.shared_term(self.id, id)
    }

    /// Builds shared key `k` in the persistent area (the shared keys below it are there
    /// already); the address of its root.
    fn persist_one(&self, k: KeyId, heap: &mut Heap) -> TermRef {
        let words = self.key(k);
        let base = GROUND_BASE + heap.ground.len() as u32;
        let mut cells = Vec::with_capacity(words.len());
        let mut pos = 0;
        let root = self.build_ground(words, &mut pos, heap, base, &mut cells);
        debug_assert_eq!(root, Cell::Ref(base), "a shared key is a compound");
        heap.ground_push(&cells)
    }

    /// One item of a shared key's own words as persistent cells (its inline compounds are at
    /// most [`SHARED_MIN_WORDS`] words, so this recursion is shallow).
    fn build_ground(
        &self,
        words: &[u32],
        pos: &mut usize,
        heap: &mut Heap,
        base: u32,
        out: &mut Vec<Cell>,
    ) -> Cell {
        // A shared key holds no variable: its atomic items decode as anywhere else.
        if let Some(c) = Self::decode_atomic(words, pos, heap, &mut Vec::new()) {
            return c;
        }
        if words[*pos] == T_GROUND {
            let id = words[*pos + 1];
            *pos += 2;
            return Cell::Ref(
                heap.shared_term(self.id, id)
                    .expect("the shared keys below are persisted first"),
            );
        }
        let (f, n) = (Sym(words[*pos + 1]), words[*pos + 2]);
        *pos += 3;
        let h = out.len();
        out.push(Cell::Functor(f, n));
        out.extend(std::iter::repeat_n(Cell::Int(0), n as usize));
        for k in 1..=n as usize {
            let c = self.build_ground(words, pos, heap, base, out);
            out[h + k] = c;
        }
        Cell::Ref(base + h as u32)
    }

    fn decode_shallow(
        &self,
        words: &[u32],
        pos: &mut usize,
        heap: &mut Heap,
        vars: &mut Vec<TermRef>,
        depth: u32,
    ) -> Cell {
        if let Some(c) = Self::decode_atomic(words, pos, heap, vars) {
            return c;
        }
        if depth >= RECURSION_DEPTH {
            return self.decode_deep(words, pos, heap, vars);
        }
        if words[*pos] == T_GROUND {
            let id = words[*pos + 1];
            *pos += 2;
            if let Some(at) = self.ground_term(id, heap) {
                return Cell::Ref(at);
            }
            // Another store's heap: decoded on the ordinary cells.
            let shared = self.key(id);
            return self.decode_shallow(shared, &mut 0, heap, vars, depth + 1);
        }
        let f = Sym(words[*pos + 1]);
        let n = words[*pos + 2];
        *pos += 3;
        let h = heap.compound_shell(f, n);
        for k in 1..=n {
            let c = self.decode_shallow(words, pos, heap, vars, depth + 1);
            // A fresh variable decoded directly into its slot would point elsewhere; keep Ref.
            heap.cells[(h + k) as usize] = c;
        }
        Cell::Ref(h)
    }

    /// [`KeyStore::decode_cell`] with explicit stacks: the argument slots still to fill, and
    /// the word sequences being read (a shared subterm's words are read in place of its
    /// reference, then reading goes on after the reference).
    fn decode_deep(
        &self,
        words: &[u32],
        pos: &mut usize,
        heap: &mut Heap,
        vars: &mut Vec<TermRef>,
    ) -> Cell {
        const ROOT: u32 = u32::MAX;
        let mut slots = std::mem::take(&mut heap.decode_slots);
        let slots_base = slots.len();
        slots.push(ROOT);
        // The nested word sequences being read: (key, position); the root sequence is `words`.
        let mut sources: Vec<(KeyId, usize)> = Vec::new();
        let mut root = Cell::Int(0);
        while slots.len() > slots_base {
            let slot = slots.pop().expect("non-empty");
            // The item for this slot starts where the innermost unfinished sequence is.
            while let Some(&(k, p)) = sources.last() {
                if p < self.key(k).len() {
                    break;
                }
                sources.pop();
            }
            let (seq, at): (&[u32], &mut usize) = match sources.last_mut() {
                Some((k, p)) => (self.key(*k), p),
                None => (words, &mut *pos),
            };
            let cell = if let Some(c) = Self::decode_atomic(seq, at, heap, vars) {
                c
            } else if seq[*at] == T_GROUND {
                let id = seq[*at + 1];
                *at += 2;
                match self.ground_term(id, heap) {
                    Some(known) => Cell::Ref(known),
                    None => {
                        sources.push((id, 0));
                        // The shared term fills this same slot: read it next.
                        slots.push(slot);
                        continue;
                    }
                }
            } else {
                let f = Sym(seq[*at + 1]);
                let n = seq[*at + 2];
                *at += 3;
                let h = heap.compound_shell(f, n);
                slots.extend((1..=n).rev().map(|k| h + k));
                Cell::Ref(h)
            };
            if slot == ROOT {
                root = cell;
            } else {
                heap.cells[slot as usize] = cell;
            }
        }
        slots.truncate(slots_base);
        heap.decode_slots = slots;
        root
    }
}

/// The hash of a key's words: Fx, mixed (see below).
fn hash_words(words: &[u32]) -> u32 {
    let mut h = rustc_hash::FxHasher::default();
    for &w in words {
        h.write_u32(w);
    }
    // Fx's low bits depend only on the words' low bits, and the table indexes by the low
    // bits: mix with murmur3's 64-bit finaliser (a bare fold clustered the probes of the
    // tens of millions of answers of closure_3200).
    let mut x = h.finish();
    x ^= x >> 33;
    x = x.wrapping_mul(0xff51_afd7_ed55_8ccd);
    x ^= x >> 33;
    x as u32
}
