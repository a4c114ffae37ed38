//! Algebraic decision diagrams over the decision variables: hash-consed nodes whose leaves
//! carry real numbers (a strategy's probability mass, expected utility or score).
//!
//! Used by the exact DTProbLog solver: each utility's circuit, cut at the frontier between the
//! decision levels and the chance levels, becomes an ADD over the decisions; ADDs are combined
//! pointwise with [`Add::apply`] and maximised with [`Add::argmax`].

use crate::circuit::bdd::TERMINAL;
use rustc_hash::FxHashMap;

pub type AddRef = u32;

#[derive(Clone, Copy, Debug)]
struct AddNode {
    /// `TERMINAL` for a leaf.
    level: u32,
    lo: AddRef,
    hi: AddRef,
    value: f64,
}

/// Node key for hash-consing (leaves by the bits of their value).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Key(u32, u32, u32, u64);

#[derive(Default)]
pub struct Add {
    nodes: Vec<AddNode>,
    unique: FxHashMap<Key, AddRef>,
}

impl Add {
    pub fn new() -> Add {
        Add::default()
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    fn intern(&mut self, node: AddNode) -> AddRef {
        // -0.0 and 0.0 are one leaf; NaN never occurs (callers map impossible cases to -inf).
        let bits = if node.level == TERMINAL { (node.value + 0.0).to_bits() } else { 0 };
        let key = Key(node.level, node.lo, node.hi, bits);
        if let Some(&r) = self.unique.get(&key) {
            return r;
        }
        let r = self.nodes.len() as AddRef;
        self.nodes.push(node);
        self.unique.insert(key, r);
        r
    }

    pub fn leaf(&mut self, value: f64) -> AddRef {
        self.intern(AddNode { level: TERMINAL, lo: 0, hi: 0, value })
    }

    /// The node "if `level` then `hi` else `lo`" (reduced: equal children collapse).
    pub fn node(&mut self, level: u32, lo: AddRef, hi: AddRef) -> AddRef {
        if lo == hi {
            return lo;
        }
        self.intern(AddNode { level, lo, hi, value: 0.0 })
    }

    pub fn level(&self, f: AddRef) -> u32 {
        self.nodes[f as usize].level
    }

    /// The value of a leaf.
    pub fn value(&self, f: AddRef) -> Option<f64> {
        let n = self.nodes[f as usize];
        (n.level == TERMINAL).then_some(n.value)
    }

    fn cofactors(&self, f: AddRef, level: u32) -> (AddRef, AddRef) {
        let n = self.nodes[f as usize];
        if n.level == level {
            (n.lo, n.hi)
        } else {
            (f, f)
        }
    }

    /// The pointwise combination `op(a(σ), b(σ))` for every assignment σ.
    pub fn apply(&mut self, a: AddRef, b: AddRef, op: &dyn Fn(f64, f64) -> f64) -> AddRef {
        let mut memo = FxHashMap::default();
        self.apply_rec(a, b, op, &mut memo)
    }

    fn apply_rec(&mut self, a: AddRef, b: AddRef, op: &dyn Fn(f64, f64) -> f64, memo: &mut FxHashMap<(AddRef, AddRef), AddRef>) -> AddRef {
        if let (Some(x), Some(y)) = (self.value(a), self.value(b)) {
            return self.leaf(op(x, y));
        }
        if let Some(&r) = memo.get(&(a, b)) {
            return r;
        }
        let level = self.level(a).min(self.level(b));
        let (a0, a1) = self.cofactors(a, level);
        let (b0, b1) = self.cofactors(b, level);
        let lo = self.apply_rec(a0, b0, op, memo);
        let hi = self.apply_rec(a1, b1, op, memo);
        let r = self.node(level, lo, hi);
        memo.insert((a, b), r);
        r
    }

    /// The largest leaf reachable from `root` and the assignment that reaches it: levels on
    /// the path take the branch chosen; ties go to the 0-branch at the smallest level first
    /// (so among optimal strategies the lexicographically smallest is returned). Levels the
    /// path skips are free and reported as 0. `tolerance` treats values that close as tied.
    pub fn argmax(&self, root: AddRef, tolerance: f64) -> (f64, Vec<(u32, bool)>) {
        let mut best = vec![f64::NAN; self.nodes.len()];
        let max = self.max_rec(root, &mut best);
        let mut path = Vec::new();
        let mut f = root;
        while let Some(n) = (self.nodes[f as usize].level != TERMINAL).then(|| self.nodes[f as usize]) {
            let lo = best[n.lo as usize];
            let take_lo = lo >= max - tolerance * max.abs().max(1.0);
            path.push((n.level, !take_lo));
            f = if take_lo { n.lo } else { n.hi };
        }
        (max, path)
    }

    fn max_rec(&self, f: AddRef, best: &mut [f64]) -> f64 {
        if !best[f as usize].is_nan() {
            return best[f as usize];
        }
        let n = self.nodes[f as usize];
        let v = if n.level == TERMINAL { n.value } else { self.max_rec(n.lo, best).max(self.max_rec(n.hi, best)) };
        best[f as usize] = v;
        v
    }

    /// Number of nodes (leaves included) reachable from `root`.
    pub fn size(&self, root: AddRef) -> usize {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack = vec![root];
        let mut count = 0;
        while let Some(f) = stack.pop() {
            if std::mem::replace(&mut seen[f as usize], true) {
                continue;
            }
            count += 1;
            let n = self.nodes[f as usize];
            if n.level != TERMINAL {
                stack.push(n.lo);
                stack.push(n.hi);
            }
        }
        count
    }
}

#[cfg(test)]
mod tests {
    use super::Add;

    #[test]
    fn sum_and_argmax() {
        let mut add = Add::new();
        let (zero, one, two) = (add.leaf(0.0), add.leaf(1.0), add.leaf(2.0));
        let x0 = add.node(0, zero, one); // 1 if level 0
        let x1 = add.node(1, zero, two); // 2 if level 1
        let sum = add.apply(x0, x1, &|a, b| a + b);
        let (max, path) = add.argmax(sum, 1e-12);
        assert_eq!(max, 3.0);
        assert_eq!(path, vec![(0, true), (1, true)]);
        let neg = add.apply(sum, x1, &|a, b| a - 2.0 * b);
        // 1·x0 − 2·x1: the best is x0 = 1, x1 = 0.
        let (max, path) = add.argmax(neg, 1e-12);
        assert_eq!(max, 1.0);
        assert_eq!(path, vec![(0, true), (1, false)]);
    }

    #[test]
    fn ties_prefer_zero() {
        let mut add = Add::new();
        let (a, b) = (add.leaf(5.0), add.leaf(5.0));
        assert_eq!(a, b, "equal leaves are one node");
        let one = add.leaf(1.0);
        let f = add.node(1, a, one);
        let g = add.node(0, f, a);
        let (max, path) = add.argmax(g, 1e-12);
        assert_eq!(max, 5.0);
        assert_eq!(path, vec![(0, false), (1, false)]);
    }
}
