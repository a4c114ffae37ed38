//! Zeroed slot arrays for the open-addressing tables (the key store's index, a table's packed
//! answers, the BDD unique table), written when allocated.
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
