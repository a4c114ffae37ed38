//! The tunable clause instances of a ground program: ground program + tunables → one
//! [`Instance`] per ground tunable clause (its key, bodies and choice nodes), and the circuit
//! targets that give every tunable choice a variable.

use super::{model_text, Tunable};
use crate::diagnostics::Diagnostic;
use crate::ground::ground_program::{self, GroundProgram, GroupKind, Lit, NodeId, NodeKind};
use crate::syntax::ast;
use crate::term::Term;
use rustc_hash::FxHashMap;

/// Makes the atoms that hold a tunable choice no target reaches targets too, so the circuit
/// has their variables: a choice met only on a failed branch (`path(a,a)` tried `edge(a,b)`)
/// still counts for the example that met it, with `P(head | e)` its prior.
pub(super) fn add_unused_tunables(gp: &mut GroundProgram) {
    let relevant = gp.relevant_nodes();
    let mut is_relevant = vec![false; gp.nodes.len()];
    for n in relevant {
        is_relevant[n.0 as usize] = true;
    }
    let tunable_choice = |gp: &GroundProgram, l: &Lit| {
        !l.is_neg()
            && !is_relevant[l.node().0 as usize]
            && matches!(gp.node(l.node()).kind, NodeKind::Choice { group, .. }
                if gp.groups[group as usize].kind == GroupKind::Tunable)
    };
    let owners: Vec<NodeId> = (0..gp.nodes.len() as u32)
        .map(NodeId)
        .filter(|&n| {
            gp.node(n)
                .bodies
                .iter()
                .any(|&b| gp.bodies[b as usize].iter().any(|l| tunable_choice(gp, l)))
        })
        .collect();
    for n in owners {
        let term = gp.node_term(n);
        gp.queries.push(ground_program::Target {
            term,
            lit: Some(Lit::pos(n)),
            span: Default::default(),
        });
    }
}

/// One ground instance of a tunable clause: its parameters and the circuit functions.
pub(super) struct Instance {
    /// Tunables (indices into the tunable list) of the clause, by head index.
    pub(super) heads: Vec<Option<usize>>,
    /// Fixed probabilities of the clause's other heads, by head index (NaN for tunables).
    pub(super) fixed: Vec<f64>,
    pub(super) key: Vec<Term>,
    /// The body instance's ground-program literals' OR-of-ANDs, and the choice node per head.
    pub(super) bodies: Vec<Vec<Lit>>,
    pub(super) members: Vec<(u32, NodeId)>,
    /// The arguments of each head's atom in this instance (canonical text; `None` when a
    /// head has variables the other heads do not bind).
    pub(super) args: Vec<Option<String>>,
}

/// The tunable clause instances of the ground program.
pub(super) fn instances(
    gp: &GroundProgram,
    tunables: &[Tunable],
) -> Result<Vec<Instance>, Vec<Diagnostic>> {
    let mut by_source: FxHashMap<u32, Vec<(u32, usize)>> = FxHashMap::default();
    for (k, t) in tunables.iter().enumerate() {
        by_source.entry(t.source).or_default().push((t.index, k));
    }
    // The bodies each choice node occurs in, without the choice itself.
    let mut bodies_of: FxHashMap<NodeId, Vec<Vec<Lit>>> = FxHashMap::default();
    for n in 0..gp.nodes.len() {
        for &b in &gp.nodes[n].bodies {
            let body = &gp.bodies[b as usize];
            for l in body.iter() {
                if matches!(gp.node(l.node()).kind, NodeKind::Choice { .. }) && !l.is_neg() {
                    let rest: Vec<Lit> = body.iter().copied().filter(|x| x != l).collect();
                    bodies_of.entry(l.node()).or_default().push(rest);
                }
            }
        }
    }
    let mut out = Vec::new();
    for group in &gp.groups {
        if group.kind != GroupKind::Tunable {
            continue;
        }
        let Some(heads_of) = by_source.get(&group.source) else {
            continue;
        };
        let mut heads = vec![None; group.probs.len()];
        for &(index, k) in heads_of {
            if let Some(slot) = heads.get_mut(index as usize) {
                *slot = Some(k);
            }
        }
        let mut members = group.members.clone();
        members.sort();
        // The key, from the first materialised tunable head or else the instance's bindings.
        let tunable_head = members.iter().find_map(|&(index, m)| {
            let k = heads[index as usize]?;
            match gp.node(m).kind {
                NodeKind::Choice { head, .. } => Some((k, gp.key_term(head))),
                _ => None,
            }
        });
        let (t, head) = match tunable_head {
            Some((k, head)) => (&tunables[k], Some(head)),
            None => (&tunables[heads_of[0].1], None),
        };
        let bindings = group.vars.map(|v| gp.key_term(v));
        let key = model_text::key_of(t, head.as_ref(), bindings.as_ref())?;
        let mut bodies: Vec<Vec<Lit>> = members
            .iter()
            .flat_map(|(_, m)| bodies_of.get(m).cloned().unwrap_or_default())
            .collect();
        bodies.sort();
        bodies.dedup();
        let fixed = group
            .probs
            .iter()
            .enumerate()
            .map(|(i, p)| if heads[i].is_some() { f64::NAN } else { *p })
            .collect();
        let patterns: Vec<Option<&ast::Term>> =
            heads.iter().map(|h| h.map(|k| &tunables[k].atom)).collect();
        let known: Vec<(usize, Term)> = members
            .iter()
            .filter_map(|&(index, m)| match gp.node(m).kind {
                NodeKind::Choice { head, .. } => Some((index as usize, gp.key_term(head))),
                _ => None,
            })
            .collect();
        let args = model_text::head_args(&patterns, &known);
        out.push(Instance {
            heads,
            fixed,
            key,
            bodies,
            members,
            args,
        });
    }
    Ok(out)
}
