//! MPE: ground program + circuit → the most probable world consistent with the evidence,
//! `argmax_w P(w ∧ e)` over the assignments of every relevant choice group, and its
//! probability.
//!
//! One upward sweep of the flat evidence circuit in the max-product semiring
//! ([`MaxProduct`]: log space, so it cannot underflow; group-wise over the annotated
//! disjunctions' sequential encoding) and one descent that reads the world off a maximising
//! path ([`flat::argmax_path`]), the levels it skips filled with their best values.
//!
//! ProbLog 2.3's `problog mpe` solves the same problem with a MaxSAT solver over its CNF and
//! prints the same score, `P(w ∧ e)` (not conditioned on the evidence).

use crate::circuit::bdd::TRUE;
use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate;
use crate::evaluate::flat::{self, Flat};
use crate::evaluate::max_product::MaxProduct;
use crate::evaluate::semiring::Semiring;
use crate::ground::ground_program::{GroundProgram, Lit, NodeId};
use crate::term::{Literal, Term};

/// The most probable world.
#[derive(Clone, Debug)]
pub struct Mpe {
    /// The queries whose value depends on the choices, in query order (duplicates removed),
    /// with their value in the world. Queries that are certain or impossible are left out, as
    /// `problog mpe` does.
    pub queries: Vec<Literal>,
    /// Every relevant choice in node order, by its [`crate::label`] name, true iff the world
    /// chooses it.
    pub choices: Vec<Literal>,
    /// `ln P(world ∧ evidence)`.
    pub log_probability: f64,
    pub circuit_nodes: usize,
}

/// The most probable world given the evidence, and its probability `P(w ∧ e)`.
pub fn solve(
    gp: &GroundProgram,
    circuit: &Circuit,
    labels: &[Option<Term>],
) -> Result<Mpe, Vec<Diagnostic>> {
    evaluate::check_weights(gp, circuit, false)?;
    let semiring = MaxProduct::new(circuit);
    let flat = Flat::new(circuit, &[circuit.evidence]);
    let max = flat::sweep(&flat, &semiring);
    let best = flat::root_value(&flat, &semiring, &max, 0);
    if flat.roots[0] == 0 || best == f64::NEG_INFINITY {
        return Err(vec![inconsistent(gp)]);
    }
    // Descend along a maximising path; the levels it skips take their best values.
    let mut assignment = vec![false; semiring.len() as usize];
    let mut from = 0;
    for (level, take_hi) in flat::argmax_path(&flat, &semiring, &max, 0) {
        semiring.fill_skipped(&mut assignment, from, level);
        assignment[level as usize] = take_hi;
        from = semiring.open_after(level, take_hi);
    }
    semiring.fill_skipped(&mut assignment, from, semiring.len());
    // A group's levels after its true head are irrelevant: keep only the first true head.
    for l in 1..assignment.len() {
        let start = semiring.group_start[l] as usize;
        if start != l && (start..l).any(|k| assignment[k]) {
            assignment[l] = false;
        }
    }
    let mut choices: Vec<(NodeId, bool)> = circuit
        .vars
        .iter()
        .zip(&assignment)
        .map(|(v, &a)| (v.node, a))
        .collect();
    choices.sort();
    let choices = choices
        .into_iter()
        .map(|(n, v)| {
            let name = labels[n.0 as usize].clone();
            Literal::new(name.unwrap_or_else(|| gp.node_term(n)), v)
        })
        .collect();
    let mut queries: Vec<Literal> = Vec::new();
    for q in &gp.queries {
        let Some(lit) = q.lit else { continue };
        if gp.node(lit.node()).certain || queries.iter().any(|l| l.term == q.term) {
            continue;
        }
        queries.push(Literal::new(
            q.term.clone(),
            value_of(circuit, lit, &assignment),
        ));
    }
    Ok(Mpe {
        queries,
        choices,
        log_probability: best,
        circuit_nodes: flat.len() - 2,
    })
}

/// The value of a ground literal in the world given by a full assignment of the levels.
pub fn value_of(circuit: &Circuit, lit: Lit, assignment: &[bool]) -> bool {
    let bdd = &circuit.bdd;
    let mut f = circuit.node_bdd[lit.node().0 as usize];
    while f > TRUE {
        let n = bdd.nodes[f as usize];
        f = if assignment[n.level as usize] {
            n.hi
        } else {
            n.lo
        };
    }
    (f == TRUE) != lit.is_neg()
}

fn inconsistent(gp: &GroundProgram) -> Diagnostic {
    let mut d = Diagnostic::new(
        ErrorClass::InconsistentEvidenceError,
        "tablog::mpe::inconsistent_evidence",
        "inconsistent evidence: no world satisfies the evidence",
    )
    .help("evidence must be possible in at least one world");
    if let Some((t, _)) = gp.evidence.first() {
        d = d.at(t.span, "evidence");
    }
    d
}
