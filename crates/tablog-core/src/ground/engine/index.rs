//! First-argument indexing: (predicate, bound first argument of a call) → the clauses whose
//! head can match it, in program order.
//!
//! Input: a predicate and the call's first-argument key. Output: the clauses with that key
//! and those whose head has a variable (or no indexable) first argument, merged in clause
//! order: exactly the clauses `run_clauses` would not skip by comparing keys, so the answers
//! and their order do not change. A predicate's [`ArgIndex`] is built at its first call with
//! a bound first argument, when it has at least [`MIN_CLAUSES`] clauses, and kept in the
//! program (`Predicate::index`) for later runs; smaller predicates are scanned.

use crate::ir::program::{ArgIndex, ArgKey, ClauseId, Program};
use crate::ir::term::PredKey;

/// Below this many clauses a linear scan is as fast as the index.
const MIN_CLAUSES: usize = 16;

/// The clauses of `pred` a call whose first argument has key `arg` can match, in order;
/// `None` when `pred` is small (scan all its clauses).
pub(super) fn candidates(prog: &Program, pred: PredKey, arg: ArgKey) -> Option<Vec<ClauseId>> {
    let p = prog.preds.get(&pred)?;
    if p.clauses.len() < MIN_CLAUSES {
        return None;
    }
    let index = p.index.get_or_init(|| {
        let mut index = ArgIndex::default();
        for &cid in &p.clauses {
            match prog.clauses[cid as usize].first_arg {
                Some(key) => index.by_key.entry(key).or_default().push(cid),
                None => index.open.push(cid),
            }
        }
        index
    });
    let keyed = index.by_key.get(&arg).map_or(&[][..], |v| v.as_slice());
    let open = &index.open;
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::with_capacity(keyed.len() + open.len());
    while i < keyed.len() || j < open.len() {
        if j == open.len() || (i < keyed.len() && keyed[i] < open[j]) {
            out.push(keyed[i]);
            i += 1;
        } else {
            out.push(open[j]);
            j += 1;
        }
    }
    Some(out)
}
