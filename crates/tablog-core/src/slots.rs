//! Slot arrays for the open-addressing tables: zeroed ones written at allocation, and
//! [`HashSlots`], the index of ids by hash that the key store and the BDD unique table share.
//!
//! `vec![0; n]` asks the allocator for zeroed memory, which the kernel maps lazily to its
//! shared zero page: a table's first probe of a page reads it there, and the insert that
//! follows faults again to copy it, flushing the TLB of every core the process runs on.
//! Written zeros fault once per page. `bn_11` compiled in 0.28 s with lazily zeroed unique
//! tables and 0.21 s with written ones (a third of the time in those second faults and their
//! cross-core flushes).

/// `n` zero slots whose pages are already written.
pub(crate) fn written_zeros<T: Copy + Default>(n: usize) -> Vec<T> {
    let mut v = Vec::with_capacity(n);
    v.resize(n, T::default());
    v
}

/// An open-addressing index of `u32` ids by a 32-bit hash of what they stand for (linear
/// probing, at most three quarters full: a probe's run mostly stays in one cache line). A slot
/// holds the hash in its high half and the id + 1 in its low half (0 is empty), so a probe
/// compares hashes before it looks at what an id stands for, and growing rehashes from the
/// slots alone. One probe both finds an id and, when there is none, names the empty slot a new
/// one goes to: a general map looked up, then hashed and probed again to insert.
pub(crate) struct HashSlots {
    slots: Vec<u64>,
    len: usize,
}

/// The outcome of [`HashSlots::probe`].
pub(crate) enum Probe {
    /// The id whose entry matched.
    Found(u32),
    /// None matched: the slot a new id of this hash takes (see [`HashSlots::fill`]).
    Vacant { slot: usize, hash: u32 },
}

impl Default for HashSlots {
    fn default() -> Self {
        HashSlots::with_capacity(0)
    }
}

impl HashSlots {
    /// An index with room for `n` ids before it grows.
    pub(crate) fn with_capacity(n: usize) -> HashSlots {
        let size = (n * 4 / 3 + 1).next_power_of_two().max(16);
        HashSlots {
            slots: written_zeros(size),
            len: 0,
        }
    }

    /// The id of hash `hash` that `is` accepts, or the slot for a new one.
    #[inline]
    pub(crate) fn probe(&self, hash: u32, is: impl Fn(u32) -> bool) -> Probe {
        let mask = self.slots.len() - 1;
        let mut i = hash as usize & mask;
        loop {
            match self.slots[i] {
                0 => return Probe::Vacant { slot: i, hash },
                s => {
                    let id = (s as u32).wrapping_sub(1);
                    if (s >> 32) as u32 == hash && is(id) {
                        return Probe::Found(id);
                    }
                }
            }
            i = (i + 1) & mask;
        }
    }

    /// Records `id` in the slot a [`Probe::Vacant`] named (nothing was added since).
    #[inline]
    pub(crate) fn fill(&mut self, slot: usize, hash: u32, id: u32) {
        self.slots[slot] = Self::entry(hash, id);
        self.len += 1;
        if self.len * 4 > self.slots.len() * 3 {
            let size = self.slots.len() * 2;
            let old = std::mem::replace(&mut self.slots, written_zeros(size));
            for s in old.into_iter().filter(|&s| s != 0) {
                self.place(s);
            }
        }
    }

    /// Adds `id` without looking for an equal one (rebuilding from distinct ids); the index
    /// must have room (see [`HashSlots::with_capacity`]).
    pub(crate) fn insert_distinct(&mut self, hash: u32, id: u32) {
        self.place(Self::entry(hash, id));
        self.len += 1;
        debug_assert!(self.len * 4 <= self.slots.len() * 3);
    }

    fn entry(hash: u32, id: u32) -> u64 {
        (hash as u64) << 32 | (id as u64 + 1)
    }

    fn place(&mut self, s: u64) {
        let mask = self.slots.len() - 1;
        let mut i = (s >> 32) as usize & mask;
        while self.slots[i] != 0 {
            i = (i + 1) & mask;
        }
        self.slots[i] = s;
    }

    /// Heap bytes.
    pub(crate) fn bytes(&self) -> usize {
        self.slots.len() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every id added is found again by its hash and value, across growth and in an index
    /// rebuilt from the same ids; a value never added is not (its hash collides on purpose).
    #[test]
    fn finds_what_it_holds_across_growth() {
        let values: Vec<u64> = (0..5000u64).map(|k| k * 7919 % 10007).collect();
        let hash = |v: u64| (v % 613) as u32; // many equal hashes
        let mut index = HashSlots::with_capacity(4);
        for (id, &v) in values.iter().enumerate() {
            match index.probe(hash(v), |i| values[i as usize] == v) {
                Probe::Found(_) => panic!("{v} is new"),
                Probe::Vacant { slot, hash } => index.fill(slot, hash, id as u32),
            }
        }
        let mut rebuilt = HashSlots::with_capacity(values.len());
        for (id, &v) in values.iter().enumerate() {
            rebuilt.insert_distinct(hash(v), id as u32);
        }
        for t in [&index, &rebuilt] {
            for (id, &v) in values.iter().enumerate() {
                let found = t.probe(hash(v), |i| values[i as usize] == v);
                assert!(matches!(found, Probe::Found(i) if i as usize == id));
            }
            let absent = 10_008;
            let probe = t.probe(hash(absent), |i| values[i as usize] == absent);
            assert!(matches!(probe, Probe::Vacant { .. }));
        }
    }
}
