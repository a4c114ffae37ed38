//! The BDD manager's unique table: node (level, lo, hi) → its index in the arena, so each
//! function has one node.
//!
//! A [`HashSlots`] index over the arena by a mix of the node's fields: one probe finds a node
//! or the slot a new one takes (the general map it replaced looked up, then hashed and probed
//! again to insert: 12% of `smokers_100`'s compilation), and a slot is 8 bytes where a map
//! entry took 17.

use super::{BddNode, BddRef};
use crate::slots::{HashSlots, Probe};

pub(super) struct UniqueTable {
    index: HashSlots,
}

impl UniqueTable {
    /// A table with room for `nodes` nodes before it grows.
    pub(super) fn with_capacity(nodes: usize) -> UniqueTable {
        UniqueTable {
            index: HashSlots::with_capacity(nodes),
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

    /// Looks `node` up; `nodes` is the arena the table indexes.
    #[inline]
    pub(super) fn probe(&self, nodes: &[BddNode], node: BddNode) -> Probe {
        self.index
            .probe(Self::hash(node), |r| nodes[r as usize] == node)
    }

    /// Records node `r` in the slot a [`Probe::Vacant`] named (nothing was added since).
    #[inline]
    pub(super) fn fill(&mut self, slot: usize, hash: u32, r: BddRef) {
        self.index.fill(slot, hash, r);
    }

    /// A table of every node of `nodes` but the two terminals.
    pub(super) fn of(nodes: &[BddNode]) -> UniqueTable {
        let mut index = HashSlots::with_capacity(nodes.len());
        for (i, &n) in nodes.iter().enumerate().skip(2) {
            index.insert_distinct(Self::hash(n), i as BddRef);
        }
        UniqueTable { index }
    }

    /// Heap bytes.
    pub(super) fn bytes(&self) -> usize {
        self.index.bytes()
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
