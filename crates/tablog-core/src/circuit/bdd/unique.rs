//! The BDD manager's unique table: node (level, lo, hi) → its index in the arena, so each
//! function has one node.
//!
//! Open addressing with linear probing over 64-bit slots, at most three quarters full: a
//! slot holds the node's 32-bit hash in its high half and its index + 1 in its low half (0 is
//! empty). One probe sequence both finds a node and, when it is new, names the empty slot it
//! goes to (a general map looked it up, then hashed and probed again to insert it: 12% of
//! `smokers_100`'s compilation); a probe compares hashes before it reads the arena; growing
//! rehashes from the slots alone; a slot is 8 bytes where a map entry took 17.

use super::{BddNode, BddRef};

pub(super) struct UniqueTable {
    slots: Vec<u64>,
    len: usize,
}

/// Where a node is: in the arena already, or not, with the slot it would take.
pub(super) enum Probe {
    Found(BddRef),
    Vacant { slot: usize, hash: u32 },
}

impl UniqueTable {
    /// A table with room for `nodes` nodes before it grows.
    pub(super) fn with_capacity(nodes: usize) -> UniqueTable {
        let size = (nodes * 4 / 3 + 1).next_power_of_two().max(16);
        UniqueTable {
            slots: crate::slots::written_zeros(size),
            len: 0,
        }
    }

    fn hash(n: BddNode) -> u32 {
        let mut x = (n.lo as u64 | (n.hi as u64) << 32) ^ (n.level as u64).rotate_left(47);
        x ^= x >> 33;
        x = x.wrapping_mul(0xff51_afd7_ed55_8ccd);
        x ^= x >> 33;
        x = x.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
        x ^= x >> 33;
        x as u32
    }

    /// Looks `node` up; `nodes` is the arena the slots index.
    #[inline]
    pub(super) fn probe(&self, nodes: &[BddNode], node: BddNode) -> Probe {
        let hash = Self::hash(node);
        let mask = self.slots.len() - 1;
        let mut i = hash as usize & mask;
        loop {
            match self.slots[i] {
                0 => return Probe::Vacant { slot: i, hash },
                s => {
                    let r = (s as u32).wrapping_sub(1);
                    if (s >> 32) as u32 == hash && nodes[r as usize] == node {
                        return Probe::Found(r);
                    }
                }
            }
            i = (i + 1) & mask;
        }
    }

    /// Records node `r` in the slot a [`Probe::Vacant`] named (nothing was added since).
    #[inline]
    pub(super) fn fill(&mut self, slot: usize, hash: u32, r: BddRef) {
        self.slots[slot] = (hash as u64) << 32 | (r as u64 + 1);
        self.len += 1;
        if self.len * 4 > self.slots.len() * 3 {
            let size = self.slots.len() * 2;
            let old = std::mem::replace(&mut self.slots, crate::slots::written_zeros(size));
            for s in old.into_iter().filter(|&s| s != 0) {
                self.place(s);
            }
        }
    }

    fn place(&mut self, s: u64) {
        let mask = self.slots.len() - 1;
        let mut i = (s >> 32) as usize & mask;
        while self.slots[i] != 0 {
            i = (i + 1) & mask;
        }
        self.slots[i] = s;
    }

    /// A table of every node of `nodes` but the two terminals.
    pub(super) fn of(nodes: &[BddNode]) -> UniqueTable {
        let mut table = UniqueTable::with_capacity(nodes.len());
        for (i, &n) in nodes.iter().enumerate().skip(2) {
            table.place((Self::hash(n) as u64) << 32 | (i as u64 + 1));
            table.len += 1;
        }
        table
    }

    /// Heap bytes.
    pub(super) fn bytes(&self) -> usize {
        self.slots.len() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every node added is found again, by equal value, across the table's growth and after
    /// a rebuild; a node never added is not.
    #[test]
    fn finds_what_it_holds_across_growth() {
        let mut nodes = vec![
            BddNode {
                level: u32::MAX,
                lo: 0,
                hi: 0
            };
            2
        ];
        let mut table = UniqueTable::with_capacity(4);
        for k in 0..5000u32 {
            let node = BddNode {
                level: k % 17,
                lo: k / 3,
                hi: k,
            };
            match table.probe(&nodes, node) {
                Probe::Found(_) => panic!("{node:?} is new"),
                Probe::Vacant { slot, hash } => {
                    nodes.push(node);
                    table.fill(slot, hash, nodes.len() as BddRef - 1);
                }
            }
        }
        let rebuilt = UniqueTable::of(&nodes);
        for t in [&table, &rebuilt] {
            for (i, &n) in nodes.iter().enumerate().skip(2) {
                assert!(matches!(t.probe(&nodes, n), Probe::Found(r) if r as usize == i));
            }
            let absent = BddNode {
                level: 3,
                lo: 1,
                hi: 0,
            };
            assert!(matches!(t.probe(&nodes, absent), Probe::Vacant { .. }));
        }
    }
}
