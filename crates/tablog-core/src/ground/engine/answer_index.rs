//! How a running table finds an answer it already has, without the global key store: an
//! answer whose arguments (at most three) are atoms or small integers packs exactly into one
//! `u64`, looked up in the table's own small map. A deterministic closure derives each answer
//! several times; the global store's index is large enough that every lookup there missed the
//! cache (closure_1600: 41% of grounding in that one load).

use super::Engine;
use crate::ground::heap::TermRef;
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
