//! How a running table finds an answer it already has, without the global key store: an
//! answer whose arguments (at most three) are atoms or small integers packs exactly into one
//! `u64`, looked up in the table's own small index ([`PackedAnswers`], which also lets
//! consumers unify with the packing instead of decoding the key). A deterministic closure derives each answer
//! several times; the global store's index is large enough that every lookup there missed the
//! cache (closure_1600: 41% of grounding in that one load).

use super::Engine;
use crate::ground::heap::TermRef;
use crate::ir::symbol::Sym;
use crate::ir::term::Cell;

impl Engine<'_> {
    /// `goal`'s arguments packed into a `u64`, if they all fit: one field per argument (64,
    /// 32 or 21 bits for one, two or three arguments), whose low bit says atom (0) or integer
    /// (1) and whose other bits hold the atom's number or the zigzag-coded integer. The packing
    /// is injective for a fixed functor, which all answers of one table share.
    pub(super) fn packed_answer(&self, goal: TermRef) -> Option<u64> {
        let g = self.heap.deref(goal);
        let Cell::Functor(_, n) = self.heap.cell(g) else {
            return None;
        };
        let bits = match n {
            1 => 64,
            2 => 32,
            3 => 21,
            _ => return None,
        };
        let mut packed = 0u64;
        for k in 1..=n {
            let (value, tag) = match self.heap.cell(self.heap.deref(g + k)) {
                Cell::Atom(s) => (s.0 as u64, 0),
                Cell::Int(i) => (((i << 1) ^ (i >> 63)) as u64, 1),
                _ => return None,
            };
            if value >> (bits - 1) != 0 {
                return None;
            }
            let field = value << 1 | tag;
            packed = if bits < 64 {
                packed << bits | field
            } else {
                field
            };
        }
        Some(packed)
    }
}

/// A table's answers by their packing (see [`Engine::packed_answer`]): each answer's `u64`, in
/// answer order, and while the table runs an open-addressing index over them. Consumers of a
/// table whose every answer packs unify with the packing, read in order, instead of decoding
/// each answer's key from the global store (closure_3200: 10 M answers, each consumed about
/// three times, each decode a cache miss).
#[derive(Default)]
pub(super) struct PackedAnswers {
    /// Each answer's packing (0 for one that does not pack); empty once `all` is false and
    /// the table is complete.
    packed: Vec<u64>,
    /// The index: answer position + 1 of each packing (0 is empty), linear probing, at most
    /// three quarters full. Dropped when the table completes.
    slots: Vec<u32>,
    len: usize,
    /// Whether some answer does not pack (its consumers decode keys then).
    some_unpacked: bool,
}

impl PackedAnswers {
    /// The position of the answer packed as `p`, if the table has it.
    pub(super) fn find(&self, p: u64) -> Option<u32> {
        if self.slots.is_empty() {
            return None;
        }
        let mask = self.slots.len() - 1;
        let mut i = Self::home(p, mask);
        loop {
            match self.slots[i] {
                0 => return None,
                s if self.packed[s as usize - 1] == p => return Some(s - 1),
                _ => i = (i + 1) & mask,
            }
        }
    }

    /// Records the next answer, packed as `p` (`None`: it does not pack).
    pub(super) fn push(&mut self, p: Option<u64>) {
        let position = self.packed.len() as u32;
        self.packed.push(p.unwrap_or(0));
        if p.is_none() {
            self.some_unpacked = true;
            return;
        }
        self.len += 1;
        if self.len * 4 > self.slots.len() * 3 {
            let size = (self.slots.len() * 2).max(16);
            let old = std::mem::replace(&mut self.slots, crate::slots::written_zeros(size));
            for s in old.into_iter().filter(|&s| s != 0) {
                self.place(s);
            }
        }
        self.place(position + 1);
    }

    fn place(&mut self, slot: u32) {
        let mask = self.slots.len() - 1;
        let mut i = Self::home(self.packed[slot as usize - 1], mask);
        while self.slots[i] != 0 {
            i = (i + 1) & mask;
        }
        self.slots[i] = slot;
    }

    #[inline]
    fn home(p: u64, mask: usize) -> usize {
        (p.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 32) as usize & mask
    }

    /// The table completed: no more answers, no index; the packings stay for consumers if
    /// every answer has one.
    pub(super) fn complete(&mut self) {
        self.slots = Vec::new();
        if self.some_unpacked {
            self.packed = Vec::new();
        } else {
            self.packed.shrink_to_fit();
        }
    }

    /// Every answer's packing, if every answer packs.
    pub(super) fn all(&self) -> Option<&[u64]> {
        (!self.some_unpacked).then_some(&self.packed[..])
    }
}

/// Field `k` (0-based) of an `arity`-argument packing, as the cell it encodes.
#[inline]
pub(super) fn unpacked_arg(packed: u64, arity: u32, k: u32) -> Cell {
    let field = match arity {
        1 => packed,
        2 => packed >> (32 * (1 - k)) & 0xffff_ffff,
        _ => packed >> (21 * (2 - k)) & 0x1f_ffff,
    };
    let value = field >> 1;
    if field & 1 == 0 {
        Cell::Atom(Sym(value as u32))
    } else {
        Cell::Int((value >> 1) as i64 ^ -((value & 1) as i64))
    }
}
