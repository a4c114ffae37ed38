//! Conditions built from solutions: disjunction nodes, proofs expanded to their leaves (for
//! `findall/3`), the world-by-world if-then-else, and the answers of predicates with negative
//! heads.

use super::{Cont, Engine, Halt, Res};
use crate::ground::ground_program::{Lit, NodeId, NodeKind};
use crate::ground::heap::{KeyId, TermRef};

impl Engine<'_> {
    /// A literal for the disjunction of `bodies` (conjunctions of literals): `None` when one
    /// body is empty (the disjunction is certain). Auxiliary nodes are shared between equal
    /// disjunctions, so equal conditions get equal literals.
    pub fn or_node(&mut self, bodies: Vec<Vec<Lit>>) -> Result<Option<Lit>, Halt> {
        if bodies.iter().any(|b| b.is_empty()) {
            return Ok(None);
        }
        if bodies.len() == 1 && bodies[0].len() == 1 {
            return Ok(Some(bodies[0][0]));
        }
        let mut ids: Vec<u32> = bodies
            .into_iter()
            .filter_map(|mut b| Self::normalise(&mut b).then(|| self.intern_body(&b)))
            .collect();
        ids.sort_unstable();
        ids.dedup();
        let node = match self.aux_nodes.get(&ids) {
            Some(&n) => n,
            None => {
                let n = self.new_node(NodeKind::Aux)?;
                self.gp.nodes[n.0 as usize].bodies = ids.as_slice().into();
                self.aux_nodes.insert(ids, n);
                n
            }
        };
        Ok(Some(Lit::pos(node)))
    }

    /// The proofs of a conjunction expanded down to its leaves (choices and negative
    /// literals): one conjunction per proof, as ProbLog's findall/3 enumerates them.
    /// `None` when there would be more than `limit` proofs.
    pub fn branches(&self, lits: &[Lit], limit: usize) -> Option<Vec<Vec<Lit>>> {
        let mut path = Vec::new();
        let mut out = self.conj_branches(lits, limit, &mut path)?;
        for b in &mut out {
            b.sort_unstable();
            b.dedup();
        }
        out.retain(|b| !b.windows(2).any(|w| w[0].node() == w[1].node()));
        Some(out)
    }

    fn conj_branches(
        &self,
        lits: &[Lit],
        limit: usize,
        path: &mut Vec<NodeId>,
    ) -> Option<Vec<Vec<Lit>>> {
        let mut acc: Vec<Vec<Lit>> = vec![Vec::new()];
        for &l in lits {
            let alts = self.lit_branches(l, limit, path)?;
            if acc.len() * alts.len() > limit {
                return None;
            }
            acc = acc
                .iter()
                .flat_map(|a| {
                    alts.iter()
                        .map(move |b| a.iter().chain(b).copied().collect())
                })
                .collect();
        }
        Some(acc)
    }

    fn lit_branches(&self, l: Lit, limit: usize, path: &mut Vec<NodeId>) -> Option<Vec<Vec<Lit>>> {
        let node = &self.gp.nodes[l.node().0 as usize];
        if l.is_neg()
            || matches!(node.kind, NodeKind::Choice { .. })
            || node.bodies.is_empty()
            || path.contains(&l.node())
        {
            return Some(vec![vec![l]]);
        }
        path.push(l.node());
        let mut out = Vec::new();
        for &b in &node.bodies {
            let body = self.gp.bodies[b as usize].to_vec();
            let Some(mut bs) = self.conj_branches(&body, limit, path) else {
                path.pop();
                return None;
            };
            out.append(&mut bs);
            if out.len() > limit {
                path.pop();
                return None;
            }
        }
        path.pop();
        Some(out)
    }

    /// `(C -> T ; E)` and `(C *-> T ; E)`. World by world, `->` takes the first solution of
    /// `C` that holds (so solution i is conditioned on solutions 1..i-1 failing), `*->` every
    /// one; `E` runs where no solution holds. A certain solution ends the enumeration.
    pub(super) fn if_then_else(
        &mut self,
        cond: TermRef,
        then: TermRef,
        otherwise: Option<TermRef>,
        soft: bool,
        k: Cont,
    ) -> Res {
        let tag = self.fresh_tag();
        let mut sols: Vec<(KeyId, Vec<Lit>)> = Vec::new();
        let r = self.all_solutions(cond, &mut |e, lits| {
            sols.push((e.keys.encode(&e.heap, cond), lits.to_vec()));
            if lits.is_empty() && !soft {
                Err(Halt::Commit(tag))
            } else {
                Ok(())
            }
        });
        match r {
            Err(Halt::Commit(t)) if t == tag => {}
            other => other?,
        }
        let mut failed: Vec<Lit> = Vec::new();
        for (key, lits) in sols {
            let m = self.heap.mark();
            let instance = self.keys.decode(key, &mut self.heap);
            let base = self.lits.len();
            if self.heap.unify(cond, instance) {
                self.lits.extend_from_slice(&lits);
                if !soft {
                    self.lits.extend_from_slice(&failed);
                }
                let r = self.solve(then, k);
                self.lits.truncate(base);
                r?;
            }
            self.heap.undo(m);
            match self.or_node(vec![lits])? {
                None => return Ok(()),
                Some(l) => failed.push(l.negate()),
            }
        }
        match otherwise {
            Some(o) => {
                let base = self.lits.len();
                self.lits.extend_from_slice(&failed);
                let r = self.solve(o, k);
                self.lits.truncate(base);
                r
            }
            None => Ok(()),
        }
    }

    /// Answers of a predicate with negative-head clauses: each one gets its own node (the
    /// table's answer node is only the positive part).
    pub(super) fn filtered_answers(&mut self, goal: TermRef) -> Result<Vec<(KeyId, NodeId)>, Halt> {
        let mut found: Vec<(KeyId, Vec<Vec<Lit>>)> = Vec::new();
        self.all_solutions(goal, &mut |e, lits| {
            let key = e.keys.encode(&e.heap, goal);
            match found.iter_mut().find(|(k, _)| *k == key) {
                Some((_, b)) => b.push(lits.to_vec()),
                None => found.push((key, vec![lits.to_vec()])),
            }
            Ok(())
        })?;
        let mut out = Vec::new();
        for (key, bodies) in found {
            let n = self.new_node(NodeKind::Aux)?;
            for mut b in bodies {
                if Self::normalise(&mut b) {
                    let id = self.intern_body(&b);
                    let node = &mut self.gp.nodes[n.0 as usize];
                    node.certain |= b.is_empty();
                    node.bodies.push(id);
                }
            }
            out.push((key, n));
        }
        Ok(out)
    }
}
