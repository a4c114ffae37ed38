//! Evidence propagation, as ProbLog's grounder does it before it grounds the queries: which
//! answers of a non-ground query the evidence rules out.
//!
//! ProbLog sets the evidence literals and propagates them down the ground program built for
//! the evidence (a true node with one body left makes that body's literals true, a false node
//! makes a body with one literal left false, a true head of an annotated disjunction makes
//! its other heads false). While it then grounds the queries, a call whose
//! result is a propagated-false node, or which needs one, has no answer: an answer of
//! `query(c(_))` ruled out by the evidence is not reported (a ground `query(c(1))` still is,
//! with probability 0). This module computes the same: [`Propagated::new`] right after the
//! evidence is grounded, [`Propagated::is_false`] for any node later (the propagation itself
//! runs on the first question, so programs without non-ground queries never pay for it).

use super::ground_program::{GroundProgram, Lit, NodeId, NodeKind};
use rustc_hash::FxHashMap;

/// The values the evidence fixes, and how many nodes existed when they were computed.
pub struct Propagated {
    /// Computed on first use.
    fixed: Option<FxHashMap<NodeId, bool>>,
    evidence_nodes: usize,
    memo: FxHashMap<NodeId, Option<bool>>,
}

/// Propagates the evidence literals down the nodes the evidence built.
fn propagate(gp: &GroundProgram, evidence_nodes: usize) -> FxHashMap<NodeId, bool> {
    let mut fixed: FxHashMap<NodeId, bool> = FxHashMap::default();
    let mut queue: Vec<Lit> = gp
        .evidence
        .iter()
        .filter_map(|(t, v)| t.lit.map(|l| if *v { l } else { l.negate() }))
        .collect();
    // Re-examined whenever a value changes: nodes that could not propagate yet.
    let mut waiting: Vec<NodeId> = Vec::new();
    loop {
        while let Some(l) = queue.pop() {
            let n = l.node();
            if fixed.insert(n, !l.is_neg()).is_none() {
                waiting.push(n);
            }
        }
        let mut progressed = false;
        for &n in &waiting {
            if n.0 as usize >= evidence_nodes {
                continue;
            }
            let value = fixed[&n];
            for l in implied(gp, &fixed, n, value) {
                if !fixed.contains_key(&l.node()) {
                    queue.push(l);
                    progressed = true;
                }
            }
        }
        if !progressed {
            break;
        }
    }
    fixed
}

/// The other heads of choice node `n`'s group that the ground program has.
fn siblings(gp: &GroundProgram, group: u32, n: NodeId) -> impl Iterator<Item = NodeId> + '_ {
    gp.groups[group as usize]
        .members
        .iter()
        .map(|&(_, m)| m)
        .filter(move |&m| m != n)
}

/// The value of a literal under the fixed values, if known.
fn lit_value(gp: &GroundProgram, fixed: &FxHashMap<NodeId, bool>, l: Lit) -> Option<bool> {
    let n = l.node();
    let v = fixed
        .get(&n)
        .copied()
        .or_else(|| gp.nodes[n.0 as usize].certain.then_some(true))?;
    Some(v != l.is_neg())
}

/// The literals a node with a known value forces (ProbLog's downward propagation).
fn implied(
    gp: &GroundProgram,
    fixed: &FxHashMap<NodeId, bool>,
    n: NodeId,
    value: bool,
) -> Vec<Lit> {
    let node = &gp.nodes[n.0 as usize];
    if let NodeKind::Choice { group, .. } = node.kind {
        // The heads of an annotated disjunction exclude each other (ProbLog's AD constraint).
        return if value {
            siblings(gp, group, n).map(Lit::neg).collect()
        } else {
            Vec::new()
        };
    }
    if node.certain {
        return Vec::new();
    }
    let open = |b: &u32| -> Vec<Lit> {
        gp.bodies[*b as usize]
            .iter()
            .copied()
            .filter(|&l| lit_value(gp, fixed, l).is_none())
            .collect()
    };
    let body_false = |b: &u32| {
        gp.bodies[*b as usize]
            .iter()
            .any(|&l| lit_value(gp, fixed, l) == Some(false))
    };
    if value {
        // Exactly one body can still hold: all its literals hold.
        let live: Vec<&u32> = node.bodies.iter().filter(|b| !body_false(b)).collect();
        match live.as_slice() {
            [b] => open(b),
            _ => Vec::new(),
        }
    } else {
        // Every body fails: a body with one open literal (the others true) makes it false.
        node.bodies
            .iter()
            .filter(|b| !body_false(b))
            .filter_map(|b| match open(b).as_slice() {
                [l] => Some(l.negate()),
                _ => None,
            })
            .collect()
    }
}

impl Propagated {
    /// Evidence grounded so far: the current nodes are the ones propagation runs on.
    pub fn new(gp: &GroundProgram) -> Propagated {
        Propagated {
            fixed: None,
            evidence_nodes: gp.nodes.len(),
            memo: FxHashMap::default(),
        }
    }

    /// The values the evidence fixes by propagation (computed on the first call).
    pub fn fixed(&mut self, gp: &GroundProgram) -> &FxHashMap<NodeId, bool> {
        let evidence_nodes = self.evidence_nodes;
        self.fixed
            .get_or_insert_with(|| propagate(gp, evidence_nodes))
    }

    /// Whether ProbLog would find no derivation of this node while grounding the queries: its
    /// propagated value is false, or (for a node the queries built) every body needs a false
    /// literal; a node the queries built is true when one body has only true literals.
    pub fn is_false(&mut self, gp: &GroundProgram, n: NodeId) -> bool {
        self.value(gp, n) == Some(false)
    }

    fn value(&mut self, gp: &GroundProgram, n: NodeId) -> Option<bool> {
        let evidence_nodes = self.evidence_nodes;
        let fixed = self
            .fixed
            .get_or_insert_with(|| propagate(gp, evidence_nodes));
        if let Some(&v) = fixed.get(&n) {
            return Some(v);
        }
        let node = &gp.nodes[n.0 as usize];
        if node.certain {
            return Some(true);
        }
        if let NodeKind::Choice { group, .. } = node.kind {
            // A head grounded after the evidence whose sibling the evidence made true.
            let excluded = siblings(gp, group, n).any(|m| fixed.get(&m) == Some(&true));
            return excluded.then_some(false);
        }
        if (n.0 as usize) < self.evidence_nodes {
            return None;
        }
        if let Some(&v) = self.memo.get(&n) {
            return v;
        }
        // Cycles count as unknown while they are being evaluated.
        self.memo.insert(n, None);
        let mut all_false = true;
        let mut some_true = false;
        for &b in &node.bodies {
            let values: Vec<Option<bool>> = gp.bodies[b as usize]
                .iter()
                .map(|&l| self.value(gp, l.node()).map(|v| v != l.is_neg()))
                .collect();
            if !values.contains(&Some(false)) {
                all_false = false;
            }
            if values.iter().all(|v| *v == Some(true)) {
                some_true = true;
            }
        }
        let v = if some_true {
            Some(true)
        } else {
            all_false.then_some(false)
        };
        self.memo.insert(n, v);
        v
    }
}
