//! The ground program under construction: nodes (atoms, auxiliaries), bodies interned once,
//! and the bodies (derivations) recorded for an atom's node.

use super::{Engine, Halt};
use crate::diagnostics::ErrorClass;
use crate::ground::ground_program::{Lit, Node, NodeId, NodeKind};
use crate::ground::heap::KeyId;

impl Engine<'_> {
    /// A new node of `kind` without bodies, within the node budget.
    pub(super) fn new_node(&mut self, kind: NodeKind) -> Result<NodeId, Halt> {
        if self.gp.nodes.len() >= self.budget.max_nodes {
            return Err(self.error(
                ErrorClass::GroundingLimit,
                "tablog::ground::node_budget",
                format!("the ground program exceeds {} nodes", self.budget.max_nodes),
            ));
        }
        let id = NodeId(self.gp.nodes.len() as u32);
        self.gp.nodes.push(Node {
            kind,
            bodies: Default::default(),
            certain: false,
        });
        Ok(id)
    }

    /// Sorts and deduplicates `lits` in place; false if it holds a literal and its negation.
    pub(super) fn normalise(lits: &mut Vec<Lit>) -> bool {
        lits.sort_unstable();
        lits.dedup();
        !lits.windows(2).any(|w| w[0].node() == w[1].node())
    }

    /// The id of a normalised body; allocates only for a body not seen before.
    pub(super) fn intern_body(&mut self, lits: &[Lit]) -> u32 {
        if let Some(&b) = self.body_ids.get(lits) {
            return b;
        }
        let id = self.gp.bodies.len() as u32;
        let boxed: Box<[Lit]> = lits.into();
        self.gp.bodies.push(boxed.clone());
        self.body_ids.insert(boxed, id);
        id
    }

    /// A node that is certainly true (for `query(\+ A)` when `A` has no answers).
    pub fn certain_node(&mut self) -> Result<NodeId, Halt> {
        let n = self.new_node(NodeKind::Aux)?;
        let b = self.intern_body(&[]);
        let node = &mut self.gp.nodes[n.0 as usize];
        node.bodies.push(b);
        node.certain = true;
        Ok(n)
    }

    /// The node of instance `key` of a builtin query, created on first use.
    pub(super) fn query_atom_node(&mut self, key: KeyId) -> Result<NodeId, Halt> {
        if let Some(&n) = self.query_atom_nodes.get(&key) {
            return Ok(n);
        }
        let n = self.new_node(NodeKind::Atom(key))?;
        self.query_atom_nodes.insert(key, n);
        Ok(n)
    }

    /// Records a derivation of `node` from `lits` (in any order). Dropped when the node is
    /// certain already, when the body holds a literal and its negation, or when it was recorded
    /// before; an empty body makes the node certain.
    pub(super) fn add_body(&mut self, node: NodeId, lits: &[Lit]) {
        if self.gp.nodes[node.0 as usize].certain {
            return;
        }
        let mut scratch = std::mem::take(&mut self.body_scratch);
        scratch.clear();
        scratch.extend_from_slice(lits);
        let consistent = Self::normalise(&mut scratch);
        let b = consistent.then(|| self.intern_body(&scratch));
        self.body_scratch = scratch;
        let Some(b) = b else { return };
        if self.gp.bodies[b as usize].is_empty() {
            // Certain from now on, and a certain node takes no more bodies: nothing to
            // remember in `node_bodies`.
            let n = &mut self.gp.nodes[node.0 as usize];
            n.certain = true;
            n.bodies.clear();
            n.bodies.push(b);
            self.changes += 1;
            return;
        }
        if self.node_bodies.insert((node, b)) {
            self.gp.nodes[node.0 as usize].bodies.push(b);
            self.changes += 1;
        }
    }
}
