//! More evidence on a compiled program: a ground program, its circuit and ground atoms with
//! their observed values → the same program and circuit with the atoms conjoined into the
//! evidence, when that is exactly what grounding and compiling afresh with them would give;
//! otherwise both are left unchanged (see [`super::Session::conjoin_evidence`]).

use crate::circuit::Circuit;
use crate::ground::ground_program::{GroundProgram, Lit, NodeId, Target};
use crate::term::Term;

/// Conjoins `added` into the evidence of `gp` and `circuit`; `false` (nothing changed) when
/// some atom is not a derived atom of `gp`, is not compiled in `circuit` (it is outside the
/// targets' dependency graph) or lies in a cycle (a cyclic component's members that nothing
/// else used may have been eliminated unsolved) or was dropped after compilation (a circuit
/// compiled for its targets only), or when the circuit's budget runs out.
pub(super) fn conjoin(
    gp: &mut GroundProgram,
    circuit: &mut Circuit,
    added: &[(Term, bool)],
) -> bool {
    // The components cover exactly the derived atoms the targets reach.
    let mut compiled_acyclic = vec![false; gp.nodes.len()];
    for scc in gp.all_components() {
        if !gp.is_cyclic(&scc) {
            compiled_acyclic[scc[0].0 as usize] = true;
        }
    }
    if circuit.targets_only {
        // Only the targets' BDDs were kept (`CompileOptions::targets_only`).
        let mut target = vec![false; gp.nodes.len()];
        for l in gp.targets().filter_map(|t| t.lit) {
            target[l.node().0 as usize] = true;
        }
        compiled_acyclic
            .iter_mut()
            .zip(&target)
            .for_each(|(c, &t)| *c &= t);
    }
    let mut found: Vec<(NodeId, bool)> = Vec::with_capacity(added.len());
    for (term, value) in added {
        // `\+ A` is a literal, not an atom (a fresh run flips the value).
        if term.is_functor("\\+", 1) || term.is_functor("not", 1) {
            return false;
        }
        match gp.atom_node(term) {
            Some(n) if compiled_acyclic[n.0 as usize] => found.push((n, *value)),
            _ => return false,
        }
    }
    let mut evidence = circuit.evidence;
    for &(n, value) in &found {
        let f = circuit.node_bdd[n.0 as usize];
        let Ok(f) = (if value { Ok(f) } else { circuit.bdd.not(f) }) else {
            return false;
        };
        let Ok(e) = circuit.bdd.and(evidence, f) else {
            return false;
        };
        evidence = e;
    }
    circuit.evidence = evidence;
    let span = gp.evidence.first().map(|(t, _)| t.span).unwrap_or_default();
    for ((term, _), (n, value)) in added.iter().zip(found) {
        let target = Target {
            term: term.clone(),
            lit: Some(Lit::pos(n)),
            span,
        };
        gp.evidence.push((target, value));
    }
    true
}
