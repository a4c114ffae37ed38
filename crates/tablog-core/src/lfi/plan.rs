//! What each example reads from the circuit: examples + instances → per example its evidence
//! root and, per instance its grounding meets, the body and head roots (BDDs built in the
//! compiled circuit's manager), deduplicated across examples.

use super::examples::Example;
use super::instances::Instance;
use crate::circuit;
use crate::circuit::bdd::{Bdd, BddRef, FALSE, TRUE};
use crate::ground::ground_program::{GroundProgram, Lit, NodeId, NodeKind};
use rustc_hash::FxHashMap;

/// Roots of all examples, deduplicated.
#[derive(Default)]
pub(super) struct RootSet {
    pub(super) list: Vec<BddRef>,
    pub(super) slot: FxHashMap<BddRef, usize>,
}

impl RootSet {
    pub(super) fn add(&mut self, r: BddRef) -> usize {
        *self.slot.entry(r).or_insert_with(|| {
            self.list.push(r);
            self.list.len() - 1
        })
    }
}

/// What to read from the sweep for one example: its evidence root, and per relevant instance
/// the body root and a root per head (`None` for heads not in the circuit: their count
/// follows from the `none` root).
pub(super) struct ExamplePlan {
    pub(super) evidence: usize,
    pub(super) instances: Vec<InstancePlan>,
    /// Per instance the example's grounding met in part, the heads it did not meet: absent
    /// from ProbLog's ground program of this example, so they do not compete with the others
    /// when the AD's weights sum to more than 1 (a single tunable beside fixed heads).
    pub(super) absent: Vec<(usize, Vec<NodeId>)>,
}

pub(super) struct InstancePlan {
    pub(super) instance: usize,
    pub(super) body: usize,
    pub(super) heads: Vec<Option<usize>>,
    /// `body ∧ no materialised head ∧ e`, when some heads are not in the circuit.
    pub(super) none: Option<usize>,
    /// Which heads count their body (ProbLog's queries, see `plan_example`), and how many
    /// times the rule's body is counted.
    pub(super) counted: Vec<bool>,
    pub(super) multiplicity: f64,
}

#[allow(clippy::too_many_arguments)]
pub(super) fn plan_example(
    gp: &GroundProgram,
    bdd: &mut Bdd,
    node_bdd: &[BddRef],
    base_evidence: BddRef,
    example: &Example,
    atom_index: &FxHashMap<String, usize>,
    atom_lits: &[Option<Lit>],
    atom_tables: &[Option<u32>],
    instances: &[Instance],
    roots: &mut RootSet,
) -> Result<ExamplePlan, crate::circuit::bdd::Exhausted> {
    let lit_bdd = |bdd: &mut Bdd, l: Lit| circuit::literal(bdd, node_bdd, l);
    let mut e = base_evidence;
    let (mut start_nodes, mut start_tables) = (Vec::new(), Vec::new());
    for (atom, value) in &example.atoms {
        let i = atom_index[atom];
        let f = match atom_lits[i] {
            Some(l) => {
                match atom_tables[i] {
                    Some(t) => start_tables.push(t),
                    None => start_nodes.push(l.node()),
                }
                lit_bdd(bdd, l)?
            }
            None => {
                start_tables.extend(atom_tables[i]);
                FALSE
            }
        };
        let f = if *value { f } else { bdd.not(f)? };
        e = bdd.and(e, f)?;
    }
    // Instances relevant to the example: the choices its own grounding would touch, as
    // ProbLog grounds each example on its own and keeps every fact it met, on failed
    // branches too (a query without a table: the choices its derivations hold).
    let mut reachable = reachable_choices(gp, &start_nodes);
    if let Some(g) = &gp.call_graph {
        reachable.extend(g.touched(&start_tables));
    }
    let mut plans = Vec::new();
    for (i, inst) in instances.iter().enumerate() {
        // The tunable heads this example's ground program reaches; none: the instance is
        // irrelevant (ProbLog queries only the tunable heads its ground program holds, so a
        // fixed head beside them does not make the instance count).
        let reached: Vec<u32> = inst
            .members
            .iter()
            .filter(|(index, m)| inst.heads[*index as usize].is_some() && reachable.contains(m))
            .map(|&(index, _)| index)
            .collect();
        if reached.is_empty() {
            continue;
        }
        // ProbLog queries every head of the AD with the arguments of each reached head; a
        // query whose arguments are not that head's own names no atom and counts 0. So a head
        // counts its body only if its arguments are among the reached heads', and the body
        // of the rule is counted once per head that does.
        let reached_args: Vec<&Option<String>> =
            reached.iter().map(|&h| &inst.args[h as usize]).collect();
        let counted: Vec<bool> = inst
            .args
            .iter()
            .map(|a| a.is_some() && reached_args.contains(&a))
            .collect();
        let multiplicity = counted.iter().filter(|&&c| c).count().max(1) as f64;
        let mut body = FALSE;
        for b in &inst.bodies {
            let mut conj = TRUE;
            for &l in b {
                let f = lit_bdd(bdd, l)?;
                conj = bdd.and(conj, f)?;
            }
            body = bdd.or(body, conj)?;
        }
        let body_e = bdd.and(body, e)?;
        let mut heads = vec![None; inst.heads.len()];
        let mut any = FALSE;
        for &(index, m) in &inst.members {
            let h = node_bdd[m.0 as usize];
            any = bdd.or(any, h)?;
            let r = bdd.and(h, body_e)?;
            heads[index as usize] = Some(roots.add(r));
        }
        let none = if inst.members.len() < inst.heads.len() {
            let not_any = bdd.not(any)?;
            Some(roots.add(bdd.and(not_any, body_e)?))
        } else {
            None
        };
        plans.push(InstancePlan {
            instance: i,
            body: roots.add(body_e),
            heads,
            none,
            counted,
            multiplicity,
        });
    }
    let absent = instances
        .iter()
        .enumerate()
        .filter_map(|(i, inst)| {
            let unmet: Vec<NodeId> = inst
                .members
                .iter()
                .map(|&(_, m)| m)
                .filter(|m| !reachable.contains(m))
                .collect();
            (!unmet.is_empty() && unmet.len() < inst.members.len()).then_some((i, unmet))
        })
        .collect();
    Ok(ExamplePlan {
        evidence: roots.add(e),
        instances: plans,
        absent,
    })
}

/// Choice nodes reachable from `start` through bodies: the choices of the example's own
/// ground program.
pub(super) fn reachable_choices(
    gp: &GroundProgram,
    start: &[NodeId],
) -> rustc_hash::FxHashSet<NodeId> {
    let mut seen = vec![false; gp.nodes.len()];
    let mut stack: Vec<NodeId> = start.to_vec();
    let mut groups = rustc_hash::FxHashSet::default();
    while let Some(n) = stack.pop() {
        if std::mem::replace(&mut seen[n.0 as usize], true) {
            continue;
        }
        if let NodeKind::Choice { .. } = gp.node(n).kind {
            groups.insert(n);
        }
        for &b in &gp.node(n).bodies {
            stack.extend(gp.bodies[b as usize].iter().map(|l| l.node()));
        }
    }
    groups
}
