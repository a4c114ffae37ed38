//! Collecting solutions: `findall/3`, `all/3`, `all_or_none/3`.
//!
//! Over a probabilistic goal these are probabilistic, as in ProbLog: every subset of the
//! solutions that can hold together gives its own result list, conditioned on exactly those
//! solutions holding. `findall/3` has one element per *proof* (so an answer with two proofs
//! can appear twice), `all/3` one per distinct answer and never the empty list;
//! `all_or_none/3` also gives the empty list. A goal inside a cycle through the caller is an
//! `IndirectCallCycleError`, since its solutions are not known yet.

use super::{mode_error, terms, unify_then, Builtin};
use crate::diagnostics::ErrorClass;
use crate::ground::engine::{Cont, Engine, Halt, Res};
use crate::ground::ground_program::Lit;
use crate::ground::heap::{KeyId, TermRef};

pub const TABLE: &[(&str, u32, Builtin)] = &[
    ("findall", 3, |e, a, k| collect(e, a, k, Mode::Proofs)),
    ("all", 3, |e, a, k| {
        collect(e, a, k, Mode::Answers { allow_none: false })
    }),
    ("all_or_none", 3, |e, a, k| {
        collect(e, a, k, Mode::Answers { allow_none: true })
    }),
];

#[derive(Clone, Copy, PartialEq)]
enum Mode {
    /// findall/3: one element per proof.
    Proofs,
    /// all/3 and all_or_none/3: one element per distinct answer.
    Answers { allow_none: bool },
}

/// Most probabilistic elements a collected list may have (2^n candidate lists).
const MAX_UNCERTAIN: usize = 20;
/// Most proofs expanded per solution before it is kept as one element.
const MAX_BRANCHES: usize = 256;

/// One element of the result list: the template instance and when it is present (`None`:
/// always).
struct Element {
    key: KeyId,
    lit: Option<Lit>,
}

fn collect(e: &mut Engine, args: TermRef, k: Cont, mode: Mode) -> Res {
    // ProbLog's modes: the result is a variable or a (possibly partial) list.
    let result = e.heap.deref(args + 2);
    if !e.heap.is_var(result) && !terms::is_list(e, result) {
        let shown = e.show(result);
        return Err(mode_error(
            e,
            &format!("the result `{shown}` of a collecting call is neither a variable nor a list"),
        ));
    }
    let mut found: Vec<(KeyId, KeyId, Vec<Lit>)> = Vec::new();
    let template = args;
    let goal = args + 1;
    let mut record = |e: &mut Engine, lits: &[Lit]| {
        let key = e.keys.encode(&e.heap, template);
        let answer = e.keys.encode_seq(&e.heap, 0, &[template, goal]);
        found.push((key, answer, lits.to_vec()));
        Ok(())
    };
    // findall/3 counts proofs: enumerate them without tables while that stays bounded.
    if mode == Mode::Proofs && e.proofs_untabled(goal, &mut record)? {
        let elements = proof_elements(e, found)?;
        return emit_lists(e, args + 2, &elements, true, k);
    }
    found.clear();
    let cycle = e.solutions_outside_cycles(goal, &mut |e, lits| {
        let key = e.keys.encode(&e.heap, template);
        let answer = e.keys.encode_seq(&e.heap, 0, &[template, goal]);
        found.push((key, answer, lits.to_vec()));
        Ok(())
    })?;
    if let Some(low) = cycle {
        let involved = e.tables_from(low);
        return Err(e.error(
            ErrorClass::IndirectCallCycleError,
            "tablog::builtin::collect_cycle",
            format!(
                "indirect cycle: the collected goal depends on the caller (through {})",
                involved.join(", ")
            ),
        ));
    }
    let elements = match mode {
        Mode::Proofs => proof_elements(e, found)?,
        Mode::Answers { .. } => answer_elements(e, found)?,
    };
    let allow_none = match mode {
        Mode::Proofs => true,
        Mode::Answers { allow_none } => allow_none,
    };
    emit_lists(e, args + 2, &elements, allow_none, k)
}

/// One element per proof, in ProbLog's order. ProbLog groups the proofs by solution (in the
/// order the solutions are first found), then sorts them stably by the newest circuit node
/// each proof uses, numbering nodes as its grounding of the collected goal creates them: a
/// literal when first met, a conjunction of two or more literals right after its literals, a
/// fact without probability when it is used (so a certain proof is a fresh node). A proof that
/// is one negated literal sorts first (ProbLog keys it by the negative node number).
fn proof_elements(
    e: &mut Engine,
    found: Vec<(KeyId, KeyId, Vec<Lit>)>,
) -> Result<Vec<Element>, Halt> {
    let mut numbered: rustc_hash::FxHashMap<u32, i64> = rustc_hash::FxHashMap::default();
    let mut next = 0i64;
    let mut fresh = || {
        next += 1;
        next
    };
    let mut groups: Vec<Vec<(i64, Element)>> = Vec::new();
    let mut group_of: rustc_hash::FxHashMap<KeyId, usize> = rustc_hash::FxHashMap::default();
    for (key, answer, lits) in found {
        e.charge(1 + lits.len() as u64)?;
        let proofs = e
            .branches(&lits, MAX_BRANCHES)
            .unwrap_or_else(|| vec![lits.clone()]);
        for p in proofs {
            let mut newest = 0;
            for l in &p {
                let n = *numbered.entry(l.node().0).or_insert_with(&mut fresh);
                newest = newest.max(n);
            }
            let order = match p.as_slice() {
                [l] if l.is_neg() => -newest,
                [_] => newest,
                _ => fresh(),
            };
            let el = Element {
                key,
                lit: e.or_node(vec![p])?,
            };
            let g = *group_of.entry(answer).or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
            groups[g].push((order, el));
        }
    }
    let mut out: Vec<(i64, Element)> = groups.into_iter().flatten().collect();
    out.sort_by_key(|(order, _)| *order);
    Ok(out.into_iter().map(|(_, el)| el).collect())
}

fn answer_elements(
    e: &mut Engine,
    found: Vec<(KeyId, KeyId, Vec<Lit>)>,
) -> Result<Vec<Element>, Halt> {
    let mut groups: Vec<(KeyId, Vec<Vec<Lit>>)> = Vec::new();
    let mut group_of: rustc_hash::FxHashMap<KeyId, usize> = rustc_hash::FxHashMap::default();
    for (key, answer, lits) in found {
        e.charge(1 + lits.len() as u64)?;
        match group_of.get(&answer) {
            Some(&g) => groups[g].1.push(lits),
            None => {
                group_of.insert(answer, groups.len());
                groups.push((key, vec![lits]));
            }
        }
    }
    groups
        .into_iter()
        .map(|(key, bodies)| {
            Ok(Element {
                key,
                lit: e.or_node(bodies)?,
            })
        })
        .collect()
}

/// Every consistent choice of present elements gives a list, conditioned on the present
/// elements holding and the absent ones not.
fn emit_lists(
    e: &mut Engine,
    result: TermRef,
    elements: &[Element],
    allow_none: bool,
    k: Cont,
) -> Res {
    let uncertain: Vec<usize> = (0..elements.len())
        .filter(|&i| elements[i].lit.is_some())
        .collect();
    if uncertain.len() > MAX_UNCERTAIN {
        return Err(e.error(
            ErrorClass::GroundingLimit,
            "tablog::builtin::collect_budget",
            format!("a collected goal has {} uncertain solutions: more than {MAX_UNCERTAIN} would give too many lists", uncertain.len()),
        ));
    }
    for mask in (0..1u32 << uncertain.len()).rev() {
        let present = |i: usize| match uncertain.iter().position(|&u| u == i) {
            Some(bit) => mask & (1 << bit) != 0,
            None => true,
        };
        let mut cond: Vec<Lit> = Vec::new();
        let mut items = Vec::new();
        for (i, el) in elements.iter().enumerate() {
            let here = present(i);
            if here {
                items.push(el.key);
            }
            if let Some(l) = el.lit {
                cond.push(if here { l } else { l.negate() });
            }
        }
        cond.sort_unstable();
        cond.dedup();
        if cond.windows(2).any(|w| w[0].node() == w[1].node()) || (items.is_empty() && !allow_none)
        {
            continue;
        }
        e.charge(items.len() as u64)?;
        let m = e.heap.mark();
        let terms: Vec<TermRef> = items
            .iter()
            .map(|&key| e.keys.decode(key, &mut e.heap))
            .collect();
        let list = e.heap.list(&terms, None);
        let base = e.lits.len();
        e.lits.extend_from_slice(&cond);
        let r = unify_then(e, result, list, k);
        e.lits.truncate(base);
        e.heap.undo(m);
        r?;
    }
    Ok(())
}
