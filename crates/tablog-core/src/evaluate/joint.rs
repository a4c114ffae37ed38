//! The weighted count of a conjunction `a ∧ b` of two nodes of one flat circuit, without
//! building it: a simultaneous descent over the pair (the apply of AND, but every pair's value
//! is memoised instead of a node being made).
//!
//! `a ∧ e` for each query `a` and the evidence `e` used to be conjoined in the circuit, which
//! made the circuit quadratic where many queries each touch the whole evidence (measured in
//! docs/benchmarks.md, "Design measurements"); counting the pairs costs about as many steps as the conjunction
//! would have made nodes, but needs memory only for one query at a time, and nothing is left
//! in the arena.

use crate::evaluate::flat::Flat;
use crate::evaluate::semiring::Semiring;
use rustc_hash::FxHashMap;

/// Flat indices of the terminals.
const FALSE: u32 = 0;
const TRUE: u32 = 1;

/// Counts `a ∧ b` for many pairs over one flat circuit, reusing its memo and the weights table.
pub struct PairCounter<'a, S: Semiring> {
    flat: &'a Flat,
    /// The upward values of every node reachable from the pairs counted (the weighted count of
    /// each node's function over the levels below it).
    value: &'a [S::Value],
    /// `(w(x), w(¬x))` by level.
    weights: Vec<(S::Value, S::Value)>,
    zero: S::Value,
    memo: FxHashMap<u64, S::Value>,
    stack: Vec<(u32, u32)>,
    /// Pairs evaluated so far (each combines two children: two edges).
    pub pairs: u64,
}

impl<'a, S: Semiring> PairCounter<'a, S> {
    /// The semiring must be normalised: a level that one side skips then contributes a factor
    /// of one.
    pub fn new(flat: &'a Flat, s: &S, value: &'a [S::Value]) -> Self {
        assert!(
            s.normalised(),
            "the paired count assumes normalised weights"
        );
        let weights = (0..flat.levels()).map(|l| s.weights(l)).collect();
        PairCounter {
            flat,
            value,
            weights,
            zero: s.zero(),
            memo: FxHashMap::default(),
            stack: Vec::new(),
            pairs: 0,
        }
    }

    /// The value of a pair if it is known without descending: a terminal side, equal sides,
    /// or memoised.
    fn known(&self, x: u32, y: u32) -> Option<S::Value> {
        if x == FALSE || y == FALSE {
            Some(self.zero)
        } else if x == TRUE || x == y {
            Some(self.value[y as usize])
        } else if y == TRUE {
            Some(self.value[x as usize])
        } else {
            self.memo.get(&key(x, y)).copied()
        }
    }

    /// `WMC(a ∧ b)`.
    pub fn count(&mut self, s: &S, a: u32, b: u32) -> S::Value {
        if let Some(v) = self.known(a, b) {
            return v;
        }
        self.memo.clear();
        self.stack.clear();
        self.stack.push(ordered(a, b));
        while let Some(&(x, y)) = self.stack.last() {
            if self.memo.contains_key(&key(x, y)) {
                self.stack.pop();
                continue;
            }
            let (nx, ny) = (self.flat.nodes[x as usize], self.flat.nodes[y as usize]);
            let level = nx.level.min(ny.level);
            let (x0, x1) = if nx.level == level {
                (nx.lo, nx.hi)
            } else {
                (x, x)
            };
            let (y0, y1) = if ny.level == level {
                (ny.lo, ny.hi)
            } else {
                (y, y)
            };
            match (self.known(x0, y0), self.known(x1, y1)) {
                (Some(lo), Some(hi)) => {
                    let (wt, wf) = self.weights[level as usize];
                    self.memo
                        .insert(key(x, y), s.plus(s.times(wt, hi), s.times(wf, lo)));
                    self.stack.pop();
                }
                (lo, hi) => {
                    if lo.is_none() {
                        self.stack.push(ordered(x0, y0));
                    }
                    if hi.is_none() {
                        self.stack.push(ordered(x1, y1));
                    }
                }
            }
        }
        self.pairs += self.memo.len() as u64;
        self.memo[&key(a, b)]
    }
}

fn ordered(x: u32, y: u32) -> (u32, u32) {
    if x < y {
        (x, y)
    } else {
        (y, x)
    }
}

/// The memo key of an unordered pair.
fn key(x: u32, y: u32) -> u64 {
    let (x, y) = ordered(x, y);
    (x as u64) << 32 | y as u64
}
