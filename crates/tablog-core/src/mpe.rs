//! MPE: ground program + circuit → the most probable world consistent with the evidence,
//! `argmax_w P(w ∧ e)` over the assignments of every relevant choice group, and its
//! probability.
//!
//! One upward max-product pass over the evidence's BDD (in log space, so it cannot underflow)
//! and one descent that reads the world off a maximising path. The circuit encodes an
//! annotated disjunction with heads h1..hk sequentially (`hj = ¬b1 ∧ … ∧ ¬b(j−1) ∧ bj`), so a
//! world is not an assignment of the variables: once `bj` is true the later levels of the
//! group are irrelevant and are *summed* (their factor is 1), not maximised, and a group with
//! no head true takes its "none" probability `1 − Σ p`. A level the BDD skips is therefore
//! maximised group-wise: `best(l) = max(w(l), (1 − w(l)) · best(l + 1))` within a group,
//! which is the most probable remaining head (or none) given that the earlier heads are false.
//! (Reduction guarantees that a path enters a group at its first level or skips it whole, and
//! leaves it right after its true head.)
//!
//! ProbLog 2.3's `problog mpe` solves the same problem with a MaxSAT solver over its CNF and
//! prints the same score, `P(w ∧ e)` (not conditioned on the evidence).

use crate::circuit::bdd::{BddRef, FALSE, TERMINAL, TRUE};
use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate;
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

/// Per-level tables of the group-wise maximisation (all in log space).
struct Levels {
    lw: Vec<f64>,
    lnw: Vec<f64>,
    group_start: Vec<u32>,
    group_end: Vec<u32>,
    /// `ln best(l)`: the best completion of `l`'s group from `l` on, earlier heads false.
    suffix: Vec<f64>,
    /// `cum[l]`: sum of `suffix` over the group starts below `l` (whole skipped groups).
    cum: Vec<f64>,
}

impl Levels {
    fn new(circuit: &Circuit) -> Levels {
        let n = circuit.vars.len();
        let w: Vec<f64> = circuit.vars.iter().map(|v| v.weight).collect();
        let (lw, lnw): (Vec<f64>, Vec<f64>) = w.iter().map(|&w| (w.ln(), (1.0 - w).ln())).unzip();
        let mut group_start = vec![0u32; n];
        let mut group_end = vec![n as u32; n];
        for l in 0..n {
            let same = l > 0 && circuit.vars[l - 1].group == circuit.vars[l].group;
            group_start[l] = if same { group_start[l - 1] } else { l as u32 };
        }
        for l in (0..n).rev() {
            let same = l + 1 < n && circuit.vars[l + 1].group == circuit.vars[l].group;
            group_end[l] = if same { group_end[l + 1] } else { l as u32 + 1 };
        }
        let mut suffix = vec![0.0; n];
        for l in (0..n).rev() {
            let next = if l as u32 + 1 == group_end[l] {
                0.0
            } else {
                suffix[l + 1]
            };
            suffix[l] = lw[l].max(lnw[l] + next);
        }
        let mut cum = vec![0.0; n + 1];
        for l in 0..n {
            cum[l + 1] = cum[l]
                + if group_start[l] == l as u32 {
                    suffix[l]
                } else {
                    0.0
                };
        }
        Levels {
            lw,
            lnw,
            group_start,
            group_end,
            suffix,
            cum,
        }
    }

    fn len(&self) -> u32 {
        self.lw.len() as u32
    }

    /// The best log-factor of the levels `from..to` that a BDD edge skips, where `from` is the
    /// first undecided level (a group start, or the level after a false head of its group).
    fn skip(&self, from: u32, to: u32) -> f64 {
        let to = if to == TERMINAL { self.len() } else { to };
        if from >= to {
            return 0.0;
        }
        let end = self.group_end[from as usize];
        let falses = |a: u32, b: u32| (a..b).map(|l| self.lnw[l as usize]).sum::<f64>();
        if to < end {
            // Entering mid-group: only the path with the skipped heads false reaches `to`.
            return falses(from, to);
        }
        let start_to = if to == self.len() {
            to
        } else {
            self.group_start[to as usize]
        };
        self.suffix[from as usize] + self.cum[start_to as usize] - self.cum[end as usize]
            + falses(start_to, to)
    }

    /// Sets the levels `from..to` of `assignment` to the maximiser of [`Levels::skip`].
    fn fill_skip(&self, assignment: &mut [bool], from: u32, to: u32) {
        let to = if to == TERMINAL { self.len() } else { to };
        let mut l = from;
        while l < to {
            let end = self.group_end[l as usize];
            if to < end {
                return; // heads before `to` stay false
            }
            let next = if l + 1 == end {
                0.0
            } else {
                self.suffix[l as usize + 1]
            };
            if self.lw[l as usize] > self.lnw[l as usize] + next {
                assignment[l as usize] = true;
                l = end;
            } else {
                l += 1;
            }
        }
    }

    /// Log-values of the two branches of a node at `level` with children `hi` and `lo`.
    fn branches(
        &self,
        level: u32,
        hi_level: u32,
        lo_level: u32,
        m_hi: f64,
        m_lo: f64,
    ) -> (f64, f64) {
        let l = level as usize;
        let hi = self.lw[l] + self.skip(self.group_end[l], hi_level) + m_hi;
        let lo = self.lnw[l] + self.skip(level + 1, lo_level) + m_lo;
        (hi, lo)
    }
}

/// The most probable world given the evidence, and its probability `P(w ∧ e)`.
pub fn solve(
    gp: &GroundProgram,
    circuit: &Circuit,
    labels: &[Option<Term>],
) -> Result<Mpe, Vec<Diagnostic>> {
    evaluate::check_weights(gp, circuit, false)?;
    let bdd = &circuit.bdd;
    let levels = Levels::new(circuit);
    let root = circuit.evidence;
    let seen = bdd.reachable(&[root]);
    let mut max = vec![f64::NEG_INFINITY; bdd.nodes.len()];
    max[TRUE as usize] = 0.0;
    for i in 2..bdd.nodes.len() {
        if seen[i] {
            let n = bdd.nodes[i];
            let (hi, lo) = levels.branches(
                n.level,
                bdd.level(n.hi),
                bdd.level(n.lo),
                max[n.hi as usize],
                max[n.lo as usize],
            );
            max[i] = hi.max(lo);
        }
    }
    let best = levels.skip(0, bdd.level(root)) + max[root as usize];
    if root == FALSE || best == f64::NEG_INFINITY {
        return Err(vec![inconsistent(gp)]);
    }
    // Descend along a maximising path; ties go to the false branch.
    let mut assignment = vec![false; levels.len() as usize];
    let (mut f, mut from): (BddRef, u32) = (root, 0);
    while f > TRUE {
        let n = bdd.nodes[f as usize];
        levels.fill_skip(&mut assignment, from, n.level);
        let (hi, lo) = levels.branches(
            n.level,
            bdd.level(n.hi),
            bdd.level(n.lo),
            max[n.hi as usize],
            max[n.lo as usize],
        );
        let take_hi = hi > lo + 1e-12;
        assignment[n.level as usize] = take_hi;
        from = if take_hi {
            levels.group_end[n.level as usize]
        } else {
            n.level + 1
        };
        f = if take_hi { n.hi } else { n.lo };
    }
    levels.fill_skip(&mut assignment, from, TERMINAL);
    // A group's levels after its true head are irrelevant: keep only the first true head.
    for l in 1..assignment.len() {
        if levels.group_start[l] as usize != l
            && (levels.group_start[l] as usize..l).any(|k| assignment[k])
        {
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
        circuit_nodes: bdd.size(&[root]),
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
