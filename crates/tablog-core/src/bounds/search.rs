//! The anytime search of one query: a cone and the evidence → lower and upper bounds on
//! `P(q ∧ e)` and `P(¬q ∧ e)` that tighten with every expansion.
//!
//! The search splits the possible worlds by assigning choice groups one at a time, most
//! probable open part first. Every open part (a partial assignment of mass `m`) holds its
//! interval evaluation ([`super::interval`]): it contributes `m · [L, U]` of `q ∧ e` and of
//! `¬q ∧ e`, so the sums over all parts bound both joint probabilities from the start, and
//! a part whose bounds meet (every world in it decides `q` and `e` alike, or its children are
//! independent and exact) is closed for good. An open part is split on the group its widest
//! child leads to: from the undecided root with the largest uncertainty, down through the
//! literal with the largest one, to a choice. When no part is open the sums are the exact
//! joint probabilities.

use super::interval::{Cone, Intervals, UNASSIGNED};
use crate::ground::ground_program::{GroundProgram, Lit, NodeKind};
use std::collections::BinaryHeap;

/// `[lower P(q ∧ e), upper P(q ∧ e), lower P(¬q ∧ e), upper P(¬q ∧ e)]`.
pub type Joint = [f64; 4];

/// One step of a partial assignment: `group` takes `value`, after the steps of `parent`.
#[derive(Clone, Copy)]
struct Step {
    parent: u32,
    group: u32,
    value: u32,
}

const ROOT: u32 = u32::MAX;

/// An open part of the worlds.
struct Part {
    mass: f64,
    /// Its last step (ROOT for the whole space).
    path: u32,
    /// The group to split it on.
    branch: u32,
    /// Its bounds per unit of mass.
    joint: Joint,
}

/// A heap entry: the part's width (mass × its bounds' spread), then its index.
struct Open(f64, u32);

impl PartialEq for Open {
    fn eq(&self, other: &Self) -> bool {
        self.0.total_cmp(&other.0).is_eq() && self.1 == other.1
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0).then(other.1.cmp(&self.1))
    }
}

pub struct QuerySearch {
    /// The query literal (`None`: no derivation, probability 0).
    query: Option<Lit>,
    /// The evidence, as literals that must hold.
    evidence: Vec<Lit>,
    cone: Cone,
    parts: Vec<Part>,
    heap: BinaryHeap<Open>,
    steps: Vec<Step>,
    /// The closed parts' sums.
    closed: Joint,
    /// The open parts' sums, kept up to date as parts open and close.
    open: Joint,
    pub expanded: u64,
    /// Scratch: the current assignment, the intervals, the walk's visit marks.
    assigned: Vec<u32>,
    intervals: Intervals,
    visited: Vec<u32>,
    stamp: u32,
}

impl QuerySearch {
    pub fn new(gp: &GroundProgram, query: Option<Lit>, evidence: Vec<Lit>, cone: Cone) -> Self {
        let mut s = QuerySearch {
            query,
            evidence,
            cone,
            parts: Vec::new(),
            heap: BinaryHeap::new(),
            steps: Vec::new(),
            closed: [0.0; 4],
            open: [0.0; 4],
            expanded: 0,
            assigned: vec![UNASSIGNED; gp.groups.len()],
            intervals: Intervals::new(gp),
            visited: vec![0; gp.nodes.len()],
            stamp: 0,
        };
        s.add_part(gp, 1.0, ROOT);
        s
    }

    /// The joint bounds now: closed plus open parts.
    pub fn joint(&self) -> Joint {
        let mut j = self.closed;
        for (a, b) in j.iter_mut().zip(self.open) {
            *a += b;
        }
        j
    }

    /// The joint bounds summed afresh from the parts (no drift from the running sums).
    pub fn joint_exactly(&self) -> Joint {
        let mut j = self.closed;
        for Open(_, i) in self.heap.iter() {
            let part = &self.parts[*i as usize];
            for (a, b) in j.iter_mut().zip(part.joint) {
                *a += part.mass * b;
            }
        }
        j
    }

    pub fn is_finished(&self) -> bool {
        self.heap.is_empty()
    }

    pub fn open_parts(&self) -> usize {
        self.heap.len()
    }

    /// Bytes held by the search's parts and steps.
    pub fn bytes(&self) -> usize {
        self.parts.capacity() * std::mem::size_of::<Part>()
            + self.steps.capacity() * std::mem::size_of::<Step>()
            + self.heap.capacity() * std::mem::size_of::<Open>()
    }

    /// Splits up to `count` of the widest open parts.
    pub fn expand(&mut self, gp: &GroundProgram, count: usize) {
        for _ in 0..count {
            let Some(Open(_, index)) = self.heap.pop() else {
                return;
            };
            self.expanded += 1;
            let (mass, path, branch, joint) = {
                let p = &self.parts[index as usize];
                (p.mass, p.path, p.branch, p.joint)
            };
            for (a, b) in self.open.iter_mut().zip(joint) {
                *a -= mass * b;
            }
            self.set_path(path);
            let group = &gp.groups[branch as usize];
            for value in group.outcomes() {
                let p = group.outcome_probability(value);
                if p <= 0.0 {
                    continue;
                }
                self.assigned[branch as usize] = value;
                self.steps.push(Step {
                    parent: path,
                    group: branch,
                    value,
                });
                let step = self.steps.len() as u32 - 1;
                if !self.add_part(gp, mass * p, step) {
                    self.steps.pop();
                }
            }
            self.assigned[branch as usize] = UNASSIGNED;
            self.clear_path(path);
        }
    }

    fn set_path(&mut self, mut path: u32) {
        while path != ROOT {
            let s = self.steps[path as usize];
            self.assigned[s.group as usize] = s.value;
            path = s.parent;
        }
    }

    fn clear_path(&mut self, mut path: u32) {
        while path != ROOT {
            let s = self.steps[path as usize];
            self.assigned[s.group as usize] = UNASSIGNED;
            path = s.parent;
        }
    }

    /// Evaluates the part under the current assignment; closes it or opens it. Whether it
    /// stays open (so its step must be kept).
    fn add_part(&mut self, gp: &GroundProgram, mass: f64, path: u32) -> bool {
        self.intervals.evaluate(gp, &self.cone, &self.assigned);
        let (q_lo, q_hi) = match self.query {
            Some(l) => self.intervals.of(l),
            None => (0.0, 0.0),
        };
        let (mut e_lo, mut e_hi) = (1.0, 1.0f64);
        let mut sum = 0.0;
        for &l in &self.evidence {
            let (a, b) = self.intervals.of(l);
            sum += a;
            e_hi = e_hi.min(b);
        }
        if !self.evidence.is_empty() {
            e_lo = (sum - (self.evidence.len() as f64 - 1.0))
                .max(0.0)
                .min(e_hi);
        }
        let joint = [
            (q_lo + e_lo - 1.0).max(0.0),
            q_hi.min(e_hi),
            (e_lo - q_hi).max(0.0),
            (1.0 - q_lo).min(e_hi),
        ];
        let width = (joint[1] - joint[0]) + (joint[3] - joint[2]);
        let branch = if width > 0.0 { self.branch(gp) } else { None };
        match branch {
            Some(branch) => {
                for (a, b) in self.open.iter_mut().zip(joint) {
                    *a += mass * b;
                }
                self.parts.push(Part {
                    mass,
                    path,
                    branch,
                    joint,
                });
                let index = self.parts.len() as u32 - 1;
                self.heap.push(Open(mass * width, index));
                true
            }
            None => {
                // Decided, or nothing left to split (every group is assigned, so the bounds
                // are the values): closed as they are, which is sound either way.
                for (a, b) in self.closed.iter_mut().zip(joint) {
                    *a += mass * b;
                }
                false
            }
        }
    }

    /// The group to split on: walk from the most uncertain undecided root through the most
    /// uncertain literals to an unassigned choice.
    fn branch(&mut self, gp: &GroundProgram) -> Option<u32> {
        let uncertainty = |(lo, hi): (f64, f64)| (hi - lo) + lo * (1.0 - hi);
        let roots = self.query.iter().chain(&self.evidence);
        let mut best: Option<(f64, Lit)> = None;
        for &l in roots {
            let u = uncertainty(self.intervals.of(l));
            if u > 0.0 && best.is_none_or(|(b, _)| u > b) {
                best = Some((u, l));
            }
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.visited.iter_mut().for_each(|v| *v = 0);
            self.stamp = 1;
        }
        let mut at = best?.1.node();
        loop {
            self.visited[at.0 as usize] = self.stamp;
            let node = gp.node(at);
            if let NodeKind::Choice { group, .. } = node.kind {
                if self.assigned[group as usize] == UNASSIGNED {
                    return Some(group);
                }
                break;
            }
            let mut next: Option<(f64, Lit)> = None;
            for &b in &node.bodies {
                for &l in gp.bodies[b as usize].iter() {
                    if self.visited[l.node().0 as usize] == self.stamp {
                        continue;
                    }
                    let u = uncertainty(self.intervals.of(l));
                    if u > 0.0 && next.is_none_or(|(b, _)| u > b) {
                        next = Some((u, l));
                    }
                }
            }
            match next {
                Some((_, l)) => at = l.node(),
                None => break,
            }
        }
        // The walk ran into a cycle's crude bounds: any unassigned group of the cone.
        self.cone
            .groups
            .iter()
            .copied()
            .find(|&g| self.assigned[g as usize] == UNASSIGNED)
    }
}

/// `P(q | e)` bounds from joint bounds; `None` when the evidence is impossible.
pub fn conditional(j: Joint) -> Option<(f64, f64)> {
    let [a_lo, a_hi, b_lo, b_hi] = j.map(|x| x.max(0.0));
    if a_hi + b_hi <= 0.0 {
        return None;
    }
    let lo = if a_lo + b_hi > 0.0 {
        a_lo / (a_lo + b_hi)
    } else {
        0.0
    };
    let hi = if a_hi + b_lo > 0.0 {
        a_hi / (a_hi + b_lo)
    } else {
        1.0
    };
    let lo = lo.clamp(0.0, 1.0);
    Some((lo, hi.clamp(lo, 1.0)))
}
