//! A reduced ordered BDD package: hash-consed nodes in one arena, a unique table, apply caches
//! and fixed terminals. Node `i`'s children always have smaller indices, so an ascending sweep
//! is a topological order (the evaluator relies on this).

use rustc_hash::FxHashMap;

pub type BddRef = u32;
pub const FALSE: BddRef = 0;
pub const TRUE: BddRef = 1;
/// Level of the terminals: below every variable.
pub const TERMINAL: u32 = u32::MAX;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct BddNode {
    pub level: u32,
    pub lo: BddRef,
    pub hi: BddRef,
}

/// Raised when the node budget is exhausted.
#[derive(Debug, Clone, Copy)]
pub struct OutOfNodes;

pub struct Bdd {
    pub nodes: Vec<BddNode>,
    unique: FxHashMap<BddNode, BddRef>,
    and_cache: FxHashMap<(BddRef, BddRef), BddRef>,
    or_cache: FxHashMap<(BddRef, BddRef), BddRef>,
    not_cache: FxHashMap<BddRef, BddRef>,
    pub max_nodes: usize,
}

impl Bdd {
    pub fn new(max_nodes: usize) -> Bdd {
        let t = BddNode { level: TERMINAL, lo: 0, hi: 0 };
        let u = BddNode { level: TERMINAL, lo: 1, hi: 1 };
        Bdd {
            nodes: vec![t, u],
            unique: FxHashMap::default(),
            and_cache: FxHashMap::default(),
            or_cache: FxHashMap::default(),
            not_cache: FxHashMap::default(),
            max_nodes,
        }
    }

    pub fn level(&self, f: BddRef) -> u32 {
        self.nodes[f as usize].level
    }

    fn mk(&mut self, level: u32, lo: BddRef, hi: BddRef) -> Result<BddRef, OutOfNodes> {
        if lo == hi {
            return Ok(lo);
        }
        let node = BddNode { level, lo, hi };
        if let Some(&r) = self.unique.get(&node) {
            return Ok(r);
        }
        if self.nodes.len() >= self.max_nodes {
            return Err(OutOfNodes);
        }
        let r = self.nodes.len() as BddRef;
        self.nodes.push(node);
        self.unique.insert(node, r);
        Ok(r)
    }

    /// The function "variable at `level` is true".
    pub fn var(&mut self, level: u32) -> Result<BddRef, OutOfNodes> {
        self.mk(level, FALSE, TRUE)
    }

    fn cofactors(&self, f: BddRef, level: u32) -> (BddRef, BddRef) {
        let n = self.nodes[f as usize];
        if n.level == level {
            (n.lo, n.hi)
        } else {
            (f, f)
        }
    }

    pub fn and(&mut self, a: BddRef, b: BddRef) -> Result<BddRef, OutOfNodes> {
        if a == FALSE || b == FALSE {
            return Ok(FALSE);
        }
        if a == TRUE {
            return Ok(b);
        }
        if b == TRUE || a == b {
            return Ok(a);
        }
        let key = if a < b { (a, b) } else { (b, a) };
        if let Some(&r) = self.and_cache.get(&key) {
            return Ok(r);
        }
        let level = self.level(a).min(self.level(b));
        let (a0, a1) = self.cofactors(a, level);
        let (b0, b1) = self.cofactors(b, level);
        let lo = self.and(a0, b0)?;
        let hi = self.and(a1, b1)?;
        let r = self.mk(level, lo, hi)?;
        self.and_cache.insert(key, r);
        Ok(r)
    }

    pub fn or(&mut self, a: BddRef, b: BddRef) -> Result<BddRef, OutOfNodes> {
        if a == TRUE || b == TRUE {
            return Ok(TRUE);
        }
        if a == FALSE {
            return Ok(b);
        }
        if b == FALSE || a == b {
            return Ok(a);
        }
        let key = if a < b { (a, b) } else { (b, a) };
        if let Some(&r) = self.or_cache.get(&key) {
            return Ok(r);
        }
        let level = self.level(a).min(self.level(b));
        let (a0, a1) = self.cofactors(a, level);
        let (b0, b1) = self.cofactors(b, level);
        let lo = self.or(a0, b0)?;
        let hi = self.or(a1, b1)?;
        let r = self.mk(level, lo, hi)?;
        self.or_cache.insert(key, r);
        Ok(r)
    }

    pub fn not(&mut self, a: BddRef) -> Result<BddRef, OutOfNodes> {
        if a == TRUE {
            return Ok(FALSE);
        }
        if a == FALSE {
            return Ok(TRUE);
        }
        if let Some(&r) = self.not_cache.get(&a) {
            return Ok(r);
        }
        let n = self.nodes[a as usize];
        let lo = self.not(n.lo)?;
        let hi = self.not(n.hi)?;
        let r = self.mk(n.level, lo, hi)?;
        self.not_cache.insert(a, r);
        self.not_cache.insert(r, a);
        Ok(r)
    }

    /// Marks the nodes reachable from `roots` (children have smaller indices: one reverse sweep).
    pub fn reachable(&self, roots: &[BddRef]) -> Vec<bool> {
        let mut seen = vec![false; self.nodes.len()];
        for &r in roots {
            seen[r as usize] = true;
        }
        for i in (2..self.nodes.len()).rev() {
            if seen[i] {
                let n = self.nodes[i];
                seen[n.lo as usize] = true;
                seen[n.hi as usize] = true;
            }
        }
        seen
    }

    /// Number of nodes reachable from `roots` (terminals excluded).
    pub fn size(&self, roots: &[BddRef]) -> usize {
        self.reachable(roots).iter().skip(2).filter(|&&s| s).count()
    }
}
