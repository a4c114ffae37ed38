//! Step 3 of compilation: the atoms' BDDs, one strongly connected component of the ground
//! program at a time in dependency order. An acyclic atom is the OR of its bodies' ANDs
//! ([`disjunction`], with a shared atom factored out); a cyclic component gets its least
//! fixpoint from [`fixpoint`](super::fixpoint). Atoms the evidence makes false are cut out
//! first ([`false_under_evidence`]), which splits cyclic components.

use super::bdd::{Bdd, BddRef, FALSE, TRUE};
use super::{conjunction, fixpoint, CompileError, CompileOptions, COLLECT_FROM};
use crate::ground::ground_program::{GroundProgram, Lit, NodeId, NodeKind};

/// The atoms' BDDs into `node_bdd`, one strongly connected component at a time in dependency
/// order (the atoms false under the evidence, `pruned`, left out), collecting dead nodes
/// between components once the arena is large.
///
/// With `CompileOptions::targets_only`, an atom that is no target is dropped (set FALSE) once
/// the last component that uses it is compiled, and the collection also runs when the arena
/// has used half of the node budget's headroom: in the portfolio's small first rounds, a
/// program whose live BDDs are small (a DT planning model builds 641k nodes for a 5k-node
/// circuit) then finishes within the round instead of running out of nodes on garbage.
pub(super) fn compile_atoms(
    gp: &GroundProgram,
    options: &CompileOptions,
    pruned: &[bool],
    bdd: &mut Bdd<'_>,
    node_bdd: &mut [BddRef],
) -> Result<(), CompileError> {
    let sccs = gp.components(pruned);
    bdd.status.components = sccs.len();
    let needed = needed_atoms(gp, options, &sccs);
    let dropped_after = match options.drops_inner_atoms() {
        true => Some(last_users(gp, pruned, &sccs)),
        false => None,
    };
    let budgeted = dropped_after.is_some();
    let mut collect_at = match budgeted {
        false => COLLECT_FROM,
        true => COLLECT_FROM.min(bdd.max_nodes / 2),
    };
    for (i, scc) in sccs.iter().enumerate() {
        bdd.status.component_atoms = scc.len();
        bdd.status.component_first = scc.first().map(|n| n.0);
        compile_component(gp, scc, needed.as_deref(), bdd, node_bdd)?;
        bdd.status.components_done += 1;
        bdd.report(false);
        if let Some(dropped_after) = &dropped_after {
            for &n in &dropped_after[i] {
                node_bdd[n.0 as usize] = FALSE;
            }
        }
        if bdd.nodes.len() > collect_at {
            // Between components only the nodes' BDDs are live.
            bdd.compact(node_bdd);
            collect_at = next_collection(bdd.nodes.len(), budgeted.then_some(bdd.max_nodes));
        }
    }
    Ok(())
}

/// The arena size at which to collect next, after a collection left `len` nodes: when it has
/// doubled (at least [`COLLECT_FROM`]), or, under a node `budget`, also when half the
/// headroom left is used, and never again once less than an eighth of the budget is left
/// (collecting then would only thrash before the budget runs out anyway).
fn next_collection(len: usize, budget: Option<usize>) -> usize {
    let doubled = (2 * len).max(COLLECT_FROM);
    match budget {
        None => doubled,
        Some(b) if b.saturating_sub(len) < b / 8 => usize::MAX,
        Some(b) => doubled.min(len + (b - len) / 2),
    }
}

/// For each component (by index in `sccs`), the derived atoms to drop once it is compiled:
/// those that are no target and whose last user (the last component with a body that mentions
/// them, or their own) it is. The bodies of the `pruned` atoms are kept too: the evidence's
/// "no rule for a pruned atom fires" reads them after every component.
fn last_users(gp: &GroundProgram, pruned: &[bool], sccs: &[Vec<NodeId>]) -> Vec<Vec<NodeId>> {
    let mut keep = vec![false; gp.nodes.len()];
    for t in gp.targets() {
        if let Some(l) = t.lit {
            keep[l.node().0 as usize] = true;
        }
    }
    let body_nodes = |v: NodeId, f: &mut dyn FnMut(NodeId)| {
        for &b in &gp.node(v).bodies {
            for l in gp.bodies[b as usize].iter() {
                f(l.node());
            }
        }
    };
    for (n, _) in pruned.iter().enumerate().filter(|(_, &p)| p) {
        body_nodes(NodeId(n as u32), &mut |m| keep[m.0 as usize] = true);
    }
    // The component after which each atom is used no more.
    let mut last = vec![0usize; gp.nodes.len()];
    for (i, scc) in sccs.iter().enumerate() {
        for &v in scc {
            last[v.0 as usize] = last[v.0 as usize].max(i);
            body_nodes(v, &mut |m| last[m.0 as usize] = i);
        }
    }
    let mut dropped = vec![Vec::new(); sccs.len()];
    for scc in sccs {
        for &v in scc.iter().filter(|v| !keep[v.0 as usize]) {
            dropped[last[v.0 as usize]].push(v);
        }
    }
    dropped
}

/// Derived atoms that the evidence makes false, so that they need no BDD: the atoms of negative
/// evidence and, recursively, the atoms that are the whole body of a rule for one of them
/// (`moved(O) :- hits(_, O)` with `evidence(moved(o4), false)` prunes every `hits(_, o4)`).
///
/// Why this is exact: let F be these atoms, P' the program without their rules, M and M' the
/// least models of a world. M' ⊆ M, and M' = M exactly when no rule for an F atom has a true
/// body in M' (then M' is a model of P). In every world of the evidence, F ∩ M = ∅, so
/// derivations in M never use F and M = M'. Hence `q ∧ E` = `q' ∧ E'` where primes are computed
/// in P' and `E'` = the evidence in P' ∧ "no rule for an F atom fires in P'". Cutting F out of
/// the dependency graph splits cyclic components: in `afford` a table-wide chain-reaction
/// component falls apart where the evidence says an object did not move.
pub(super) fn false_under_evidence(gp: &GroundProgram) -> Vec<bool> {
    let mut pruned = vec![false; gp.nodes.len()];
    let derived = |n: NodeId| !matches!(gp.node(n).kind, NodeKind::Choice { .. });
    let mut stack: Vec<NodeId> = gp
        .evidence
        .iter()
        .filter_map(|(t, value)| t.lit.filter(|l| l.is_neg() == *value).map(Lit::node))
        .filter(|&n| derived(n) && !gp.node(n).certain)
        .collect();
    while let Some(n) = stack.pop() {
        if std::mem::replace(&mut pruned[n.0 as usize], true) {
            continue;
        }
        for &b in &gp.node(n).bodies {
            if let [l] = *gp.bodies[b as usize] {
                if !l.is_neg() && derived(l.node()) && !pruned[l.node().0 as usize] {
                    stack.push(l.node());
                }
            }
        }
    }
    pruned
}

/// The derived atoms whose BDD something outside their own SCC uses: a target, a body of
/// another SCC or of a pruned atom (the evidence's "no rule fires"). `None` when every atom
/// must be compiled (`CompileOptions::every_atom`).
fn needed_atoms(
    gp: &GroundProgram,
    options: &CompileOptions,
    sccs: &[Vec<NodeId>],
) -> Option<Vec<bool>> {
    if options.every_atom {
        return None;
    }
    let mut scc_of = vec![u32::MAX; gp.nodes.len()];
    for (i, scc) in sccs.iter().enumerate() {
        for n in scc {
            scc_of[n.0 as usize] = i as u32;
        }
    }
    let mut needed = vec![false; gp.nodes.len()];
    for t in gp.targets() {
        if let Some(l) = t.lit {
            needed[l.node().0 as usize] = true;
        }
    }
    for v in gp.relevant_nodes() {
        let own = scc_of[v.0 as usize];
        for &b in &gp.node(v).bodies {
            for l in gp.bodies[b as usize].iter() {
                if own == u32::MAX || scc_of[l.node().0 as usize] != own {
                    needed[l.node().0 as usize] = true;
                }
            }
        }
    }
    Some(needed)
}

/// The BDD of every atom of one component: the OR of its bodies for a single acyclic atom,
/// the least fixpoint for a cycle (an error if the cycle passes through a negation).
fn compile_component(
    gp: &GroundProgram,
    scc: &[NodeId],
    needed: Option<&[bool]>,
    bdd: &mut Bdd,
    node_bdd: &mut [BddRef],
) -> Result<(), CompileError> {
    if let Some(d) = gp.negative_cycle(scc, "tablog::circuit::negative_cycle") {
        return Err(CompileError::Fatal(vec![d]));
    }
    let cyclic = gp.is_cyclic(scc);
    if !cyclic {
        let n = scc[0];
        let bodies: Vec<&[Lit]> = gp
            .node(n)
            .bodies
            .iter()
            .map(|&b| &gp.bodies[b as usize][..])
            .collect();
        node_bdd[n.0 as usize] = disjunction(bdd, node_bdd, &bodies)?;
        return Ok(());
    }
    fixpoint::least_fixpoint(gp, scc, needed, bdd, node_bdd)
}

/// The OR of `bodies` (each an AND of literals), with the atom that occurs in the most bodies
/// factored out: `(x ∧ ⋁ rest⁺) ∨ (¬x ∧ ⋁ rest⁻) ∨ ⋁ others`, recursively. A CPT row set
/// `a∧b∧c1 ∨ a∧¬b∧c2 ∨ ¬a∧b∧c3 ∨ ¬a∧¬b∧c4` then costs two products with `a` of small
/// functions instead of four products `a ∧ b` (docs/benchmarks.md, "Design measurements").
///
/// The recursion on `⋁ others` runs as a loop with the atoms' counts kept up to date (a body
/// leaves them when its atom is factored out), so an atom with thousands of bodies is not
/// recounted once per factor; the BDD operations and their order are those of the recursion.
fn disjunction(
    bdd: &mut Bdd,
    node_bdd: &[BddRef],
    bodies: &[&[Lit]],
) -> Result<BddRef, CompileError> {
    fn plain<'b>(
        bdd: &mut Bdd,
        node_bdd: &[BddRef],
        bodies: impl Iterator<Item = &'b [Lit]>,
    ) -> Result<BddRef, CompileError> {
        let mut f = FALSE;
        for body in bodies {
            let conj = conjunction(bdd, node_bdd, body)?;
            f = bdd.or(f, conj)?;
            if f == TRUE {
                break;
            }
        }
        Ok(f)
    }
    if bodies.len() < 3 {
        return plain(bdd, node_bdd, bodies.iter().copied());
    }
    let mut count: rustc_hash::FxHashMap<NodeId, usize> = rustc_hash::FxHashMap::default();
    let mut holders: rustc_hash::FxHashMap<NodeId, Vec<u32>> = rustc_hash::FxHashMap::default();
    for (i, body) in bodies.iter().enumerate() {
        for l in body.iter() {
            *count.entry(l.node()).or_default() += 1;
            holders.entry(l.node()).or_default().push(i as u32);
        }
    }
    let mut alive = vec![true; bodies.len()];
    let mut left = bodies.len();
    let mut factors: Vec<BddRef> = Vec::new();
    let rest = loop {
        let most = count
            .iter()
            .filter(|&(_, &c)| c >= 2)
            .max_by_key(|&(n, &c)| (c, std::cmp::Reverse(n.0)))
            .map(|(&n, _)| n);
        let Some(x) = most.filter(|_| left >= 3) else {
            let others = bodies.iter().zip(&alive).filter(|(_, &a)| a);
            break plain(bdd, node_bdd, others.map(|(&b, _)| b))?;
        };
        let mut pos: Vec<Vec<Lit>> = Vec::new();
        let mut neg: Vec<Vec<Lit>> = Vec::new();
        // A normalised body holds a node at most once, with one sign.
        for &i in &holders[&x] {
            if !std::mem::replace(&mut alive[i as usize], false) {
                continue;
            }
            left -= 1;
            let body = bodies[i as usize];
            for l in body.iter() {
                if let Some(c) = count.get_mut(&l.node()) {
                    *c -= 1;
                }
            }
            let at = body
                .iter()
                .position(|l| l.node() == x)
                .expect("x is in its holder");
            let rest: Vec<Lit> = [&body[..at], &body[at + 1..]].concat();
            if body[at].is_neg() {
                neg.push(rest);
            } else {
                pos.push(rest);
            }
        }
        count.remove(&x);
        let xf = node_bdd[x.0 as usize];
        let pos: Vec<&[Lit]> = pos.iter().map(|b| &b[..]).collect();
        let neg: Vec<&[Lit]> = neg.iter().map(|b| &b[..]).collect();
        let fp = disjunction(bdd, node_bdd, &pos)?;
        let fp = bdd.and(xf, fp)?;
        let fn_ = disjunction(bdd, node_bdd, &neg)?;
        let nx = bdd.not(xf)?;
        let fn_ = bdd.and(nx, fn_)?;
        factors.push(bdd.or(fp, fn_)?);
    };
    let mut f = rest;
    for factor in factors.into_iter().rev() {
        f = bdd.or(factor, f)?;
    }
    Ok(f)
}
