//! The least fixpoint of one cyclic strongly connected component: BDDs of its members from the
//! BDDs of everything below it.
//!
//! Two methods, both exact for ProbLog's least-model semantics (computed for all worlds at once):
//!
//! * **Elimination** when the component is *linear* (no body uses two members, as in
//!   reachability, `smokes(X) :- friend(X, Y), smokes(Y)` or chain reactions). The component is
//!   then the system `x_i = a_i ∨ ⋁_j c_ij ∧ x_j` with `a_i`, `c_ij` BDDs over the atoms below.
//!   Boolean functions under (∨, ∧) form a Kleene algebra with `c* = TRUE`, so the least solution
//!   comes from Gaussian (state) elimination, as for regular expressions: eliminating `x_k`
//!   drops its self-loop (`x = b ∨ c ∧ x` has least solution `b`) and substitutes
//!   `x_k = a_k ∨ ⋁_j c_kj ∧ x_j` into the rows that use it; back-substitution in reverse order
//!   gives every member. Members are eliminated cheapest first (fewest `in × out` new
//!   coefficients, a min-fill rule), and no iterate that the fixed point does not need is ever
//!   built: iterating, by contrast, builds "derivable in k steps" functions, which are often far
//!   larger than the fixpoint (`afford_12`: millions of nodes against thousands).
//! * **Semi-naive Gauss-Seidel iteration** otherwise (a body joins two members, e.g.
//!   `path(X, Y) :- path(X, Z), path(Z, Y)`): iterate from FALSE, deepest member first,
//!   recomputing only the bodies that use a member whose BDD changed, until no BDD changes
//!   (canonicity makes the test an index comparison).

use super::bdd::{Bdd, BddRef, FALSE, TRUE};
use super::{conjunction, CompileError};
use crate::ground::ground_program::{GroundProgram, Lit, NodeId};
use rustc_hash::FxHashMap;

/// Sets `node_bdd` of every member of the cyclic component `scc` to its least fixpoint, or,
/// when `needed` is given, of at least the members it marks (the others may stay FALSE).
pub(super) fn least_fixpoint(
    gp: &GroundProgram,
    scc: &[NodeId],
    needed: Option<&[bool]>,
    bdd: &mut Bdd,
    node_bdd: &mut [BddRef],
) -> Result<(), CompileError> {
    let position: FxHashMap<NodeId, usize> = scc.iter().enumerate().map(|(i, &n)| (n, i)).collect();
    let linear = scc.iter().all(|&n| {
        gp.node(n).bodies.iter().all(|&b| {
            gp.bodies[b as usize]
                .iter()
                .filter(|l| position.contains_key(&l.node()))
                .count()
                <= 1
        })
    });
    if linear {
        let needed: Vec<bool> = scc
            .iter()
            .map(|n| needed.is_none_or(|nd| nd[n.0 as usize]))
            .collect();
        eliminate(gp, scc, &position, &needed, bdd, node_bdd)
    } else {
        gauss_seidel(gp, scc, &position, bdd, node_bdd)
    }
}

/// `a[i]` and `row[i]` of [`equations`].
type Equations = (Vec<BddRef>, Vec<FxHashMap<u32, BddRef>>);

/// A linear component as equations: `a[i]` (bodies without members) and `row[i][j]` (the
/// bodies of member `i` that use member `j`, without that literal).
fn equations(
    gp: &GroundProgram,
    scc: &[NodeId],
    position: &FxHashMap<NodeId, usize>,
    bdd: &mut Bdd,
    node_bdd: &[BddRef],
) -> Result<Equations, CompileError> {
    let mut a = vec![FALSE; scc.len()];
    let mut row: Vec<FxHashMap<u32, BddRef>> = vec![FxHashMap::default(); scc.len()];
    let mut rest: Vec<Lit> = Vec::new();
    for (i, &n) in scc.iter().enumerate() {
        for &b in &gp.node(n).bodies {
            let body = &gp.bodies[b as usize];
            let member = body.iter().find_map(|l| position.get(&l.node()).copied());
            rest.clear();
            rest.extend(
                body.iter()
                    .copied()
                    .filter(|l| !position.contains_key(&l.node())),
            );
            let c = conjunction(bdd, node_bdd, &rest)?;
            match member {
                None => a[i] = bdd.or(a[i], c)?,
                // A self-loop adds nothing to a least fixpoint.
                Some(j) if j == i => {}
                Some(j) => {
                    let old = row[i].get(&(j as u32)).copied().unwrap_or(FALSE);
                    let new = bdd.or(old, c)?;
                    if new != FALSE {
                        row[i].insert(j as u32, new);
                    }
                }
            }
        }
    }
    Ok((a, row))
}

/// Members not `needed` are eliminated first, so that the rows of the needed ones mention only
/// needed members when they are eliminated: back-substitution then runs over the needed
/// members alone, and the others never get a value (they stay FALSE).
fn eliminate(
    gp: &GroundProgram,
    scc: &[NodeId],
    position: &FxHashMap<NodeId, usize>,
    needed: &[bool],
    bdd: &mut Bdd,
    node_bdd: &mut [BddRef],
) -> Result<(), CompileError> {
    let m = scc.len();
    let (mut a, mut row) = equations(gp, scc, position, bdd, node_bdd)?;
    // col[j]: the rows that use member j.
    let mut col: Vec<rustc_hash::FxHashSet<u32>> = vec![Default::default(); m];
    for (i, r) in row.iter().enumerate() {
        for &j in r.keys() {
            col[j as usize].insert(i as u32);
        }
    }
    let mut done = vec![false; m];
    let mut eliminated: Vec<usize> = Vec::with_capacity(m);
    for _ in 0..m {
        let k = (0..m)
            .filter(|&k| !done[k])
            .min_by_key(|&k| (needed[k], row[k].len() * col[k].len(), k))
            .expect("a member is left");
        done[k] = true;
        eliminated.push(k);
        let out: Vec<(u32, BddRef)> = row[k].iter().map(|(&j, &c)| (j, c)).collect();
        for &(j, _) in &out {
            col[j as usize].remove(&(k as u32));
        }
        let users: Vec<u32> = col[k].drain().collect();
        for i in users {
            let i = i as usize;
            let c = row[i].remove(&(k as u32)).expect("col and row agree");
            a[i] = bdd.or_and(a[i], c, a[k])?;
            for &(j, ckj) in &out {
                if j as usize == i {
                    continue; // a new self-loop: dropped
                }
                let old = row[i].get(&j).copied().unwrap_or(FALSE);
                let new = bdd.or_and(old, c, ckj)?;
                if new != FALSE {
                    row[i].insert(j, new);
                    col[j as usize].insert(i as u32);
                }
            }
        }
    }
    // Back-substitution: every member a row still mentions was eliminated later.
    let mut value = vec![FALSE; m];
    for &k in eliminated.iter().rev() {
        if !needed[k] {
            // Every needed member was eliminated after the unneeded ones: done.
            break;
        }
        let mut f = a[k];
        for (&j, &c) in &row[k] {
            f = bdd.or_and(f, c, value[j as usize])?;
        }
        value[k] = f;
    }
    for (i, &n) in scc.iter().enumerate() {
        node_bdd[n.0 as usize] = value[i];
    }
    Ok(())
}

fn gauss_seidel(
    gp: &GroundProgram,
    scc: &[NodeId],
    position: &FxHashMap<NodeId, usize>,
    bdd: &mut Bdd,
    node_bdd: &mut [BddRef],
) -> Result<(), CompileError> {
    let mut uses: Vec<Vec<(usize, usize)>> = vec![Vec::new(); scc.len()];
    let mut body_value: Vec<Vec<BddRef>> = Vec::with_capacity(scc.len());
    let mut dirty: Vec<Vec<bool>> = Vec::with_capacity(scc.len());
    for (i, &n) in scc.iter().enumerate() {
        let bodies = &gp.node(n).bodies;
        for (j, &b) in bodies.iter().enumerate() {
            for l in gp.bodies[b as usize].iter() {
                if let Some(&m) = position.get(&l.node()) {
                    uses[m].push((i, j));
                }
            }
        }
        body_value.push(vec![FALSE; bodies.len()]);
        dirty.push(vec![true; bodies.len()]);
    }
    loop {
        let mut changed = false;
        for (i, &n) in scc.iter().enumerate() {
            if !dirty[i].iter().any(|&d| d) {
                continue;
            }
            let bodies = &gp.node(n).bodies;
            for (j, &b) in bodies.iter().enumerate() {
                if std::mem::replace(&mut dirty[i][j], false) {
                    body_value[i][j] = conjunction(bdd, node_bdd, &gp.bodies[b as usize])?;
                }
            }
            let mut f = FALSE;
            for &v in &body_value[i] {
                f = bdd.or(f, v)?;
                if f == TRUE {
                    break;
                }
            }
            if f != node_bdd[n.0 as usize] {
                node_bdd[n.0 as usize] = f;
                changed = true;
                for &(k, j) in &uses[i] {
                    dirty[k][j] = true;
                }
            }
        }
        if !changed {
            return Ok(());
        }
    }
}
