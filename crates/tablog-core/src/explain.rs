//! Explanations: ground program + circuit → for every query its proofs (the minimal sets of
//! probabilistic choices, signed, that make it true), each proof's probability and the mass
//! it adds to the earlier ones, the query's probability and, with evidence, its conditional
//! probability.
//!
//! The proofs are the query's minimal DNF over choice literals, built bottom-up over the
//! ground program in dependency order: a body is the product of its literals' DNFs, an atom
//! the union of its bodies', a negated atom the complement of its DNF (De Morgan), a positive
//! cycle iterated from the empty DNF to its least fixpoint. Terms are normalised per choice
//! group (two heads of one annotated disjunction, or `c ∧ ¬c`, are impossible; a true head
//! implies its siblings are false) and absorbed (a superset of another proof is dropped).
//! "Minimal" is in this syntactic sense, not prime implicants: `q :- a. q :- \+a.` keeps its
//! two proofs `a` and `\+a`, as `problog explain` does.
//!
//! As `problog explain` does, proofs are listed from the most probable one down, each with
//! the probability it adds, `P(proof ∧ ¬earlier proofs)` (computed on the circuit), so the
//! added masses sum to `P(q)`; evidence does not change the proofs.

use crate::circuit::bdd::{Exhausted, FALSE, TRUE};
use crate::circuit::{self, Circuit};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::evaluate::{self, semiring::Probability};
use crate::ground::ground_program::{GroundProgram, Lit, NodeId, NodeKind};
use crate::term::{Literal, Term};

/// Largest number of proofs kept for one atom before giving up.
const MAX_PROOFS: usize = 10_000;

/// One proof of a query.
#[derive(Clone, Debug)]
pub struct Proof {
    /// The choices (by [`crate::label`] name), true or false, in node order.
    pub literals: Vec<Literal>,
    /// The probability of the proof's choices.
    pub probability: f64,
    /// The probability it adds to the proofs listed before it.
    pub added: f64,
}

/// The proofs of one query.
#[derive(Clone, Debug)]
pub struct QueryProofs {
    /// The query atom (`\+(A)` for a negated query).
    pub term: Term,
    /// `None`: the query has no derivation at all; `Some(empty)` with `certain`: it is true in
    /// every world.
    pub proofs: Option<Vec<Proof>>,
    pub certain: bool,
    /// `P(q)`, ignoring the evidence (as `problog explain` prints it).
    pub probability: f64,
    /// `P(q | e)`, when there is evidence.
    pub conditional: Option<f64>,
}

/// A DNF: minimal terms, each a sorted list of choice literals.
type Dnf = Vec<Vec<Lit>>;

/// Signed choices by printed name (the order of proofs of equal probability).
type Named = Vec<(String, bool)>;

/// The proofs of every query (in query order, duplicates removed).
pub fn explain(
    gp: &GroundProgram,
    circuit: &mut Circuit,
    labels: &[Option<Term>],
) -> Result<Vec<QueryProofs>, Vec<Diagnostic>> {
    evaluate::check_weights(gp, circuit, false)?;
    let conditional = if gp.evidence.is_empty() {
        None
    } else {
        Some(evaluate::probabilities(gp, circuit)?)
    };
    let dnfs = query_dnfs(gp)?;
    let weights: Vec<f64> = circuit.vars.iter().map(|v| v.weight).collect();
    let mut out: Vec<QueryProofs> = Vec::new();
    for (i, q) in gp.queries.iter().enumerate() {
        if out.iter().any(|e| e.term == q.term) {
            continue;
        }
        let mut entry = QueryProofs {
            term: q.term.clone(),
            proofs: None,
            certain: false,
            probability: 0.0,
            conditional: conditional.as_ref().map(|c| c[i]),
        };
        if let Some(lit) = q.lit {
            let f =
                circuit::literal(&mut circuit.bdd, &circuit.node_bdd, lit).map_err(|_| budget())?;
            entry.probability =
                evaluate::evaluate_roots(circuit, &Probability { weights: &weights }, &[f])[0];
            entry.certain = gp.node(lit.node()).certain && !lit.is_neg();
            let dnf = literal_dnf(gp, &dnfs, lit)?;
            entry.proofs = Some(proofs(gp, circuit, &weights, labels, dnf).map_err(|_| budget())?);
        }
        out.push(entry);
    }
    Ok(out)
}

/// The proofs of one DNF, most probable first, with the mass each adds.
fn proofs(
    gp: &GroundProgram,
    circuit: &mut Circuit,
    weights: &[f64],
    labels: &[Option<Term>],
    dnf: Dnf,
) -> Result<Vec<Proof>, Exhausted> {
    let name = |n: NodeId| {
        labels[n.0 as usize]
            .clone()
            .unwrap_or_else(|| gp.node_term(n))
    };
    let mut terms: Vec<(f64, Named, Vec<Lit>)> = dnf
        .into_iter()
        .map(|t| {
            (
                term_probability(gp, &t),
                t.iter()
                    .map(|l| (name(l.node()).to_string(), !l.is_neg()))
                    .collect(),
                t,
            )
        })
        .collect();
    // Most probable first; equal up to rounding (products in another order), by the names.
    let key = |p: f64| -(p * 1e12).round() as i64;
    terms.sort_by(|a, b| key(a.0).cmp(&key(b.0)).then_with(|| a.1.cmp(&b.1)));
    let mut covered = FALSE;
    let mut out = Vec::with_capacity(terms.len());
    for (probability, _, term) in terms {
        let literals = term
            .iter()
            .map(|l| Literal::new(name(l.node()), !l.is_neg()))
            .collect();
        // Conjoined deepest first, each literal lands above the conjunction so far: linear.
        let mut lits = Vec::with_capacity(term.len());
        for &l in &term {
            lits.push(circuit::literal(&mut circuit.bdd, &circuit.node_bdd, l)?);
        }
        lits.sort_by_key(|&g| std::cmp::Reverse(circuit.bdd.level(g)));
        let mut f = TRUE;
        for g in lits {
            f = circuit.bdd.and(f, g)?;
        }
        let not_covered = circuit.bdd.not(covered)?;
        let new = circuit.bdd.and(f, not_covered)?;
        let added = evaluate::evaluate_roots(circuit, &Probability { weights }, &[new])[0];
        covered = circuit.bdd.or(covered, f)?;
        out.push(Proof {
            literals,
            probability,
            added,
        });
    }
    Ok(out)
}

/// The probability of a normalised term: per choice group, the true head's probability, or
/// one minus the false heads'.
fn term_probability(gp: &GroundProgram, term: &[Lit]) -> f64 {
    let mut by_group: Vec<(u32, bool, f64)> = Vec::new();
    for &l in term {
        let (group, p) = choice(gp, l.node()).expect("proof literals are choices");
        match by_group.iter_mut().find(|(g, _, _)| *g == group) {
            Some(entry) => entry.2 += p, // only false heads share a group after normalising
            None => by_group.push((group, !l.is_neg(), p)),
        }
    }
    by_group
        .iter()
        .map(|&(_, positive, p)| if positive { p } else { (1.0 - p).max(0.0) })
        .product()
}

/// The group and probability of a choice node.
fn choice(gp: &GroundProgram, n: NodeId) -> Option<(u32, f64)> {
    match gp.node(n).kind {
        NodeKind::Choice { group, index, .. } => Some((
            group,
            gp.groups[group as usize]
                .probs
                .get(index as usize)
                .copied()
                .unwrap_or(f64::NAN),
        )),
        _ => None,
    }
}

/// The DNF of every derived node the queries reach (empty for the others).
fn query_dnfs(gp: &GroundProgram) -> Result<Vec<Dnf>, Vec<Diagnostic>> {
    let mut needed = vec![false; gp.nodes.len()];
    let mut stack: Vec<NodeId> = gp
        .queries
        .iter()
        .filter_map(|q| q.lit.map(Lit::node))
        .collect();
    while let Some(n) = stack.pop() {
        if !std::mem::replace(&mut needed[n.0 as usize], true) {
            stack.extend(
                gp.node(n)
                    .bodies
                    .iter()
                    .flat_map(|&b| gp.bodies[b as usize].iter().map(|l| l.node())),
            );
        }
    }
    let mut dnfs: Vec<Dnf> = vec![Vec::new(); gp.nodes.len()];
    for scc in gp.all_components() {
        if !needed[scc[0].0 as usize] {
            continue;
        }
        // From the empty DNF up to the least fixpoint (one pass for an acyclic atom).
        loop {
            let mut changed = false;
            for &n in &scc {
                let mut dnf: Dnf = Vec::new();
                for &b in &gp.node(n).bodies {
                    let mut body: Dnf = vec![Vec::new()];
                    for &l in gp.bodies[b as usize].iter() {
                        body = product(gp, &body, &literal_dnf(gp, &dnfs, l)?)?;
                        if body.is_empty() {
                            break;
                        }
                    }
                    dnf.extend(body);
                }
                let dnf = minimise(dnf)?;
                if dnf != dnfs[n.0 as usize] {
                    dnfs[n.0 as usize] = dnf;
                    changed = true;
                }
            }
            if !changed
                || scc.len() == 1
                    && !gp
                        .node(scc[0])
                        .bodies
                        .iter()
                        .any(|&b| gp.bodies[b as usize].iter().any(|l| l.node() == scc[0]))
            {
                break;
            }
        }
    }
    Ok(dnfs)
}

/// The DNF of a literal: a choice is itself; a derived atom its DNF, negated its complement.
fn literal_dnf(gp: &GroundProgram, dnfs: &[Dnf], l: Lit) -> Result<Dnf, Vec<Diagnostic>> {
    if choice(gp, l.node()).is_some() {
        return Ok(vec![vec![l]]);
    }
    let dnf = &dnfs[l.node().0 as usize];
    if !l.is_neg() {
        return Ok(dnf.clone());
    }
    // ¬(t1 ∨ … ∨ tn) = (¬l11 ∨ …) ∧ … ∧ (¬ln1 ∨ …)
    let mut out: Dnf = vec![Vec::new()];
    for term in dnf {
        let clause: Dnf = term.iter().map(|l| vec![l.negate()]).collect();
        out = product(gp, &out, &clause)?;
        if out.is_empty() {
            break;
        }
    }
    Ok(out)
}

/// The conjunction of two DNFs, normalised and minimal.
fn product(gp: &GroundProgram, a: &Dnf, b: &Dnf) -> Result<Dnf, Vec<Diagnostic>> {
    if a.len().saturating_mul(b.len()) > MAX_PROOFS * 10 {
        return Err(vec![too_many()]);
    }
    let mut out = Vec::with_capacity(a.len() * b.len());
    for x in a {
        for y in b {
            let mut t: Vec<Lit> = x.iter().chain(y).copied().collect();
            t.sort_unstable();
            t.dedup();
            if let Some(t) = normalise(gp, t) {
                out.push(t);
            }
        }
    }
    minimise(out)
}

/// Drops impossible terms (`c ∧ ¬c`, two heads of one group) and the false heads implied by
/// a true head of their group. `t` is sorted.
fn normalise(gp: &GroundProgram, t: Vec<Lit>) -> Option<Vec<Lit>> {
    let mut by_group: Vec<(u32, Lit)> = t
        .iter()
        .map(|&l| {
            (
                choice(gp, l.node()).map(|(g, _)| g).expect("choices only"),
                l,
            )
        })
        .collect();
    by_group.sort_unstable();
    let mut drop = Vec::new();
    for run in by_group.chunk_by(|a, b| a.0 == b.0) {
        let mut positives = run.iter().filter(|(_, l)| !l.is_neg());
        let Some(&(_, head)) = positives.next() else {
            continue;
        };
        if positives.next().is_some() || run.iter().any(|&(_, l)| l == head.negate()) {
            return None; // two heads of one group, or c ∧ ¬c
        }
        drop.extend(run.iter().map(|&(_, l)| l).filter(|l| l.is_neg()));
    }
    if drop.is_empty() {
        return Some(t);
    }
    drop.sort_unstable();
    Some(
        t.into_iter()
            .filter(|l| drop.binary_search(l).is_err())
            .collect(),
    )
}

/// Sorts the terms and removes duplicates and supersets of other terms.
fn minimise(mut dnf: Dnf) -> Result<Dnf, Vec<Diagnostic>> {
    dnf.sort_by(|a, b| a.len().cmp(&b.len()).then_with(|| a.cmp(b)));
    dnf.dedup();
    let mut out: Dnf = Vec::with_capacity(dnf.len());
    for t in dnf {
        if !out.iter().any(|k| is_subset(k, &t)) {
            out.push(t);
            if out.len() > MAX_PROOFS {
                return Err(vec![too_many()]);
            }
        }
    }
    out.sort();
    Ok(out)
}

fn is_subset(small: &[Lit], big: &[Lit]) -> bool {
    let mut it = big.iter();
    small.iter().all(|x| it.by_ref().any(|y| y == x))
}

fn too_many() -> Diagnostic {
    Diagnostic::new(
        ErrorClass::CompilationLimit,
        "tablog::explain::too_many_proofs",
        format!("a query has more than {MAX_PROOFS} proofs"),
    )
    .help("explain queries with fewer proofs; `tablog prob` computes their probability")
}

fn budget() -> Vec<Diagnostic> {
    vec![Diagnostic::new(
        ErrorClass::CompilationLimit,
        "tablog::explain::node_budget",
        "the circuit exceeds its node budget",
    )]
}
