//! The ground program in an outside format (`tablog ground --format pl|dot|cnf`):
//! [`GroundProgram`] (its part relevant to the queries, evidence and utilities) → text.
//!
//! - `pl`: a ProbLog program that gives the same answers when run again (`tablog` or `problog`).
//!   A probabilistic fact used only as itself prints as `p::a.`; any other choice is a fact
//!   of an annotated disjunction named `choice(Group, Head, Atom)` (as ProbLog names them).
//! - `dot`: the AND/OR graph for Graphviz.
//! - `cnf`: Clark's completion in DIMACS with the weights of the MC competition format
//!   (`c p weight LIT W 0`); an annotated disjunction becomes a chain of independent
//!   variables, so that the weighted model count of the CNF and a query literal, divided by
//!   that of the CNF, is the query's probability given the evidence. A positive cycle's
//!   completion would also admit unsupported loops, so a cyclic component is unrolled into
//!   derivation levels instead (see [`Cnf::unrolled`]): one model per world, its least one.

use super::ground_program::{GroundProgram, GroupKind, Lit, NodeId, NodeKind, Target};
use super::heap::KeyId;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::pretty::format_float;
use crate::term::Term;
use rustc_hash::{FxHashMap, FxHashSet};
use std::fmt::Write;

/// The formats of [`export`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    Prolog,
    Dot,
    Cnf,
}

/// The relevant ground program of `gp` in `format`; `is_builtin` tells the session's builtins
/// and control constructs (a query of one, `query((a; b))`, has a node that no exported
/// clause may define).
pub fn export(
    gp: &GroundProgram,
    format: ExportFormat,
    is_builtin: &dyn Fn(&str, usize) -> bool,
) -> Result<String, Vec<Diagnostic>> {
    let names = Names::new(gp, is_builtin);
    Ok(match format {
        ExportFormat::Prolog => prolog(gp, &names),
        ExportFormat::Dot => dot(gp, &names),
        ExportFormat::Cnf => cnf(gp, &names)?,
    })
}

/// What every relevant node is called in the export, and which choices print inline.
struct Names {
    relevant: Vec<NodeId>,
    name: FxHashMap<NodeId, String>,
    /// Choices printed as `p::a.`, the bodies `a :- choice` they replace, and those bodies'
    /// nodes.
    inline: FxHashSet<NodeId>,
    inline_bodies: FxHashSet<(NodeId, u32)>,
    inline_users: FxHashSet<NodeId>,
    /// The targets' atoms (as text) that are builtins or control constructs.
    builtin_targets: FxHashSet<String>,
}

impl Names {
    fn new(gp: &GroundProgram, is_builtin: &dyn Fn(&str, usize) -> bool) -> Names {
        let relevant = gp.relevant_nodes();
        let fresh = |base: &str| {
            let mut name = base.to_string();
            while gp.interner.lookup(&name).is_some() {
                name.push('_');
            }
            name
        };
        let (choice, aux) = (fresh("choice"), fresh("aux"));
        let mut uses: FxHashMap<Lit, Vec<(NodeId, u32)>> = FxHashMap::default();
        for &n in &relevant {
            for &b in &gp.node(n).bodies {
                for &l in gp.bodies[b as usize].iter() {
                    uses.entry(l).or_default().push((n, b));
                }
            }
        }
        let mut relevant_members: FxHashMap<u32, usize> = FxHashMap::default();
        for &n in &relevant {
            if let NodeKind::Choice { group, .. } = gp.node(n).kind {
                *relevant_members.entry(group).or_default() += 1;
            }
        }
        // A node of a non-ground answer (`p(_2)`, true for every `X` in `p(X)`) is named by
        // its text as one atom (`'p(_2)'`): read back as a clause, its variable would be a
        // fresh one in each call.
        let atom_name = |key| {
            let text = gp.key_name(key);
            if gp.key_term(key).is_ground() {
                text
            } else {
                let mut quoted = String::new();
                crate::ir::pretty::write_atom(&mut quoted, &text);
                quoted
            }
        };
        // An atom can have several nodes, one per call that derived it, and with `var/1`
        // or `nonvar/1` in a body they need not agree: one keeps the atom's name (a target's
        // node first), the others are `answer(Node, Atom)`.
        let answer = fresh("answer");
        let mut name: FxHashMap<NodeId, String> = FxHashMap::default();
        let mut owner: FxHashMap<KeyId, NodeId> = FxHashMap::default();
        let target_nodes = gp.targets().filter_map(|t| t.lit.map(Lit::node));
        for n in target_nodes.chain(relevant.iter().copied()) {
            if let NodeKind::Atom(key) = gp.node(n).kind {
                owner.entry(key).or_insert(n);
            }
        }
        let mut inline = FxHashSet::default();
        let mut inline_bodies = FxHashSet::default();
        let mut inline_users = FxHashSet::default();
        let builtin_key = |key| match gp.key_term(key).functor() {
            Some((f, arity)) => is_builtin(f, arity),
            None => false,
        };
        for &n in &relevant {
            if let NodeKind::Atom(key) = gp.node(n).kind {
                let text = if builtin_key(key) {
                    // The node of a goal such as `(a; b)`: re-run, it is derived from its
                    // parts; used in a body, it needs a name of its own.
                    format!("{aux}({})", n.0)
                } else if owner[&key] == n {
                    atom_name(key)
                } else {
                    format!("{answer}({},{})", n.0, atom_name(key))
                };
                name.insert(n, text);
            }
        }
        for &n in &relevant {
            let text = match gp.node(n).kind {
                NodeKind::Atom(_) => continue,
                NodeKind::Aux => format!("{aux}({})", n.0),
                NodeKind::Choice { group, index, head } => {
                    let used = uses.get(&Lit::pos(n)).map_or(&[][..], Vec::as_slice);
                    let sole_use = match used {
                        [(user, body)] if !uses.contains_key(&Lit::neg(n)) => Some((*user, *body)),
                        _ => None,
                    };
                    let inlined = sole_use.filter(|&(user, body)| {
                        relevant_members[&group] == 1
                            && gp.key_term(head).is_ground()
                            && owner.get(&head) == Some(&user)
                            && gp.bodies[body as usize][..] == [Lit::pos(n)]
                    });
                    match inlined {
                        Some((user, body)) => {
                            inline.insert(n);
                            inline_bodies.insert((user, body));
                            inline_users.insert(user);
                            gp.key_name(head)
                        }
                        None => format!("{choice}({group},{index},{})", atom_name(head)),
                    }
                }
            };
            name.insert(n, text);
        }
        let builtin_targets: FxHashSet<String> = gp
            .targets()
            .map(|t| target_atom(t).clone())
            .filter(|t| t.functor().is_some_and(|(f, arity)| is_builtin(f, arity)))
            .map(|t| t.to_string())
            .collect();
        Names {
            relevant,
            name,
            inline,
            inline_bodies,
            inline_users,
            builtin_targets,
        }
    }

    fn node(&self, n: NodeId) -> &str {
        &self.name[&n]
    }

    fn lit(&self, l: Lit) -> String {
        if l.is_neg() {
            // A space keeps `\+` apart from a name that starts with a symbol (`\+ -a`).
            format!("\\+ {}", self.node(l.node()))
        } else {
            self.node(l.node()).to_string()
        }
    }

    fn is_inline_body(&self, n: NodeId, b: u32) -> bool {
        self.inline_bodies.contains(&(n, b))
    }
}

/// The relevant choice nodes by group (ascending), each group's members by head index: what
/// the exports (and [`super::bayes_net`]) write a choice fact or annotated disjunction for.
pub(super) fn choice_groups(
    gp: &GroundProgram,
    relevant: &[NodeId],
) -> Vec<(u32, Vec<(u32, NodeId)>)> {
    let mut groups: FxHashMap<u32, Vec<(u32, NodeId)>> = FxHashMap::default();
    for &n in relevant {
        if let NodeKind::Choice { group, index, .. } = gp.node(n).kind {
            groups.entry(group).or_default().push((index, n));
        }
    }
    let mut groups: Vec<(u32, Vec<(u32, NodeId)>)> = groups.into_iter().collect();
    groups.sort_unstable();
    for (_, members) in &mut groups {
        members.sort_unstable();
    }
    groups
}

/// The refusal of a format that cannot hold a cycle, if one of `components` (the relevant
/// ones, [`GroundProgram::all_components`]) is cyclic: "a cycle through a: {consequence}".
pub(super) fn refuse_cycles(
    gp: &GroundProgram,
    components: &[Vec<NodeId>],
    code: &'static str,
    consequence: &str,
    help: &str,
) -> Result<(), Vec<Diagnostic>> {
    match components.iter().find(|scc| gp.is_cyclic(scc)) {
        None => Ok(()),
        Some(scc) => Err(vec![Diagnostic::new(
            ErrorClass::UnsupportedFeature,
            code,
            format!(
                "the ground program has a cycle through {}: {consequence}",
                gp.node_name(scc[0])
            ),
        )
        .help(help.to_string())]),
    }
}

/// The atom a target names (`a` for the negated query `\+a`).
fn target_atom(t: &Target) -> &Term {
    match &t.term {
        Term::Compound(f, args) if f == "\\+" && args.len() == 1 => &args[0],
        term => term,
    }
}

fn probability_text(gp: &GroundProgram, group: u32, index: u32) -> String {
    let g = &gp.groups[group as usize];
    let p = g.probs.get(index as usize).copied().unwrap_or(f64::NAN);
    match g.kind {
        GroupKind::Decision => "?".to_string(),
        GroupKind::Tunable if p.is_nan() => "t(_)".to_string(),
        GroupKind::Tunable => format!("t({})", format_float(p)),
        GroupKind::Probabilistic => format_float(p),
    }
}

fn prolog(gp: &GroundProgram, names: &Names) -> String {
    let mut out = String::from("% the ground program (tablog ground --format pl)\n");
    // Choices: inline facts, then one annotated disjunction per group.
    let groups = choice_groups(gp, &names.relevant);
    let (inline, disjunctions): (Vec<_>, Vec<_>) = groups
        .into_iter()
        .partition(|(_, members)| names.inline.contains(&members[0].1));
    for (group, members) in inline {
        let (index, n) = members[0];
        let p = probability_text(gp, group, index);
        let _ = writeln!(out, "{p}::{}.", names.node(n));
    }
    for (group, members) in disjunctions {
        let heads: Vec<String> = members
            .iter()
            .map(|&(index, n)| format!("{}::{}", probability_text(gp, group, index), names.node(n)))
            .collect();
        let _ = writeln!(out, "{}.", heads.join("; "));
    }
    let mut defined: FxHashSet<&str> = FxHashSet::default();
    let mut written: FxHashSet<String> = FxHashSet::default();
    for &n in &names.relevant {
        let node = gp.node(n);
        if matches!(node.kind, NodeKind::Choice { .. }) {
            defined.insert(names.node(n));
            continue;
        }
        let head = names.node(n);
        let mut clauses = Vec::new();
        if node.certain {
            clauses.push(format!("{head}."));
        }
        for &b in &node.bodies {
            if names.is_inline_body(n, b) {
                continue;
            }
            let body: Vec<String> = gp.bodies[b as usize]
                .iter()
                .map(|&l| names.lit(l))
                .collect();
            clauses.push(if body.is_empty() {
                format!("{head}.")
            } else {
                format!("{head} :- {}.", body.join(", "))
            });
        }
        let inlined = names.inline_users.contains(&n);
        if clauses.is_empty() && !inlined {
            clauses.push(format!("{head} :- fail."));
        }
        for clause in clauses {
            // An atom can have several nodes (one per call that derived it): same clauses.
            if written.insert(clause.clone()) {
                out.push_str(&clause);
                out.push('\n');
            }
        }
        defined.insert(head);
    }
    // A target can name an atom that grounding found equal to another node's literal (an
    // atom defined by one other atom): it gets that literal as its body.
    for t in gp.targets() {
        let atom = target_atom(t).to_string();
        if names.builtin_targets.contains(&atom) {
            continue;
        }
        let negated = !std::ptr::eq(target_atom(t), &t.term);
        let clause = match t.lit.map(|l| if negated { l.negate() } else { l }) {
            Some(l) if !l.is_neg() && names.node(l.node()) == atom => continue,
            Some(l) => format!("{atom} :- {}.", names.lit(l)),
            None if defined.contains(atom.as_str()) => continue,
            None => format!("{atom} :- fail."),
        };
        if written.insert(clause.clone()) {
            out.push_str(&clause);
            out.push('\n');
        }
    }
    for q in &gp.queries {
        let _ = writeln!(out, "query({}).", q.term.source_argument());
    }
    for (e, v) in &gp.evidence {
        let _ = writeln!(out, "evidence({}, {v}).", e.term.source_argument());
    }
    for u in &gp.utilities {
        let sign = if u.positive { "" } else { "\\+" };
        let reward = format_float(u.reward);
        let target = u.target.term.source_argument();
        let _ = writeln!(out, "utility({sign}{target}, {reward}).");
    }
    // `ensure_true`/`ensure_false` are atoms of the program: their clauses are written above.
    out
}

/// A DOT string literal.
fn quoted(text: &str) -> String {
    format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\""))
}

fn dot(gp: &GroundProgram, names: &Names) -> String {
    let mut out =
        String::from("digraph ground {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n");
    let queried: FxHashSet<NodeId> = gp
        .queries
        .iter()
        .filter_map(|q| q.lit.map(Lit::node))
        .collect();
    let observed: FxHashMap<NodeId, bool> = gp
        .evidence
        .iter()
        .filter_map(|(e, v)| e.lit.map(|l| (l.node(), *v != l.is_neg())))
        .collect();
    for &n in &names.relevant {
        let node = gp.node(n);
        let label = names.node(n);
        let mut style = match node.kind {
            NodeKind::Choice { group, index, .. } => format!(
                "shape=ellipse, label={}",
                quoted(&format!("{}::{label}", probability_text(gp, group, index)))
            ),
            NodeKind::Aux => format!("shape=diamond, label={}", quoted(&format!("OR {label}"))),
            NodeKind::Atom(_) => format!("shape=box, label={}", quoted(label)),
        };
        if queried.contains(&n) {
            style.push_str(", peripheries=2");
        }
        if let Some(&value) = observed.get(&n) {
            let colour = if value { "palegreen" } else { "lightpink" };
            let _ = write!(style, ", style=filled, fillcolor={colour}");
        }
        let _ = writeln!(out, "  n{} [{style}];", n.0);
        if node.certain {
            let _ = writeln!(out, "  n{} -> true;", n.0);
        }
        let edge = |out: &mut String, from: &str, l: Lit| {
            let neg = if l.is_neg() {
                " [style=dashed, arrowhead=odot, label=\"not\"]"
            } else {
                ""
            };
            let _ = writeln!(out, "  {from} -> n{}{neg};", l.node().0);
        };
        for &b in &node.bodies {
            match &gp.bodies[b as usize][..] {
                [] => {
                    let _ = writeln!(out, "  n{} -> true;", n.0);
                }
                [l] => edge(&mut out, &format!("n{}", n.0), *l),
                lits => {
                    let and = format!("b{}_{}", n.0, b);
                    let _ = writeln!(out, "  {and} [shape=box, style=rounded, label=\"AND\"];");
                    let _ = writeln!(out, "  n{} -> {and};", n.0);
                    for &l in lits {
                        edge(&mut out, &and, l);
                    }
                }
            }
        }
    }
    if names.relevant.iter().any(|&n| {
        let node = gp.node(n);
        node.certain
            || node
                .bodies
                .iter()
                .any(|&b| gp.bodies[b as usize].is_empty())
    }) {
        out.push_str("  true [shape=plaintext];\n");
    }
    out.push_str("}\n");
    out
}

/// Clauses of a CNF under construction, with its variable count.
#[derive(Default)]
struct Cnf {
    vars: i64,
    clauses: Vec<Vec<i64>>,
    weights: Vec<(i64, f64)>,
    comments: Vec<String>,
}

impl Cnf {
    fn var(&mut self) -> i64 {
        self.vars += 1;
        self.vars
    }

    /// `x ↔ l1 ∧ … ∧ ln`.
    fn and(&mut self, x: i64, lits: &[i64]) {
        for &l in lits {
            self.clauses.push(vec![-x, l]);
        }
        let mut back = vec![x];
        back.extend(lits.iter().map(|l| -l));
        self.clauses.push(back);
    }

    /// The members of the cyclic component `scc` as their least fixpoint: level `k` of a
    /// member (a variable of its own, the member's variable at the last level) says that it
    /// is derived within `k + 1` rounds of the immediate-consequence operator, each body
    /// reading the other members at level `k - 1` (none at level 0). A component of `n`
    /// members is complete after `n` rounds, so level `n - 1` is the fixpoint; every level is
    /// defined by equivalences, so each world has exactly one model.
    fn unrolled(
        &mut self,
        gp: &GroundProgram,
        scc: &[NodeId],
        var: &FxHashMap<NodeId, i64>,
    ) -> Result<(), Vec<Diagnostic>> {
        let member: FxHashMap<NodeId, usize> =
            scc.iter().enumerate().map(|(i, &n)| (n, i)).collect();
        let bodies: usize = scc.iter().map(|&n| gp.node(n).bodies.len()).sum();
        if scc.len().saturating_mul(bodies) > MAX_UNROLLED {
            return Err(vec![Diagnostic::new(
                ErrorClass::UnsupportedFeature,
                "tablog::export::cyclic_cnf",
                format!(
                    "the ground program has a cycle through {} of {} atoms and {} bodies: its CNF would unroll it into {} levels, over {} clauses",
                    gp.node_name(scc[0]),
                    scc.len(),
                    bodies,
                    scc.len(),
                    MAX_UNROLLED
                ),
            )
            .help("export it with `--format pl` or `--format dot`, which keep cycles")]);
        }
        let levels = scc.len();
        let mut previous: Vec<i64> = Vec::new();
        for k in 0..levels {
            let current: Vec<i64> = if k + 1 == levels {
                scc.iter().map(|n| var[n]).collect()
            } else {
                scc.iter().map(|_| self.var()).collect()
            };
            for (i, &n) in scc.iter().enumerate() {
                let node = gp.node(n);
                if node.certain {
                    self.clauses.push(vec![current[i]]);
                    continue;
                }
                // A body reads the members at the level below: none below level 0.
                let bodies: Vec<Vec<i64>> = node
                    .bodies
                    .iter()
                    .filter_map(|&b| {
                        gp.bodies[b as usize]
                            .iter()
                            .map(|&l| match member.get(&l.node()) {
                                // No negation inside a cycle (refused above).
                                Some(&j) if !l.is_neg() => previous.get(j).copied(),
                                _ => Some(signed(var, l)),
                            })
                            .collect::<Option<Vec<i64>>>()
                    })
                    .collect();
                self.define(current[i], bodies);
            }
            previous = current;
        }
        Ok(())
    }

    /// `x ↔ b1 ∨ … ∨ bn` for bodies `bi` (conjunctions of literals): a body of one literal
    /// is that literal, a longer one a variable of its own, an empty one makes `x` true.
    fn define(&mut self, x: i64, bodies: Vec<Vec<i64>>) {
        let mut alternatives = Vec::new();
        let mut certain = false;
        for lits in bodies {
            match lits[..] {
                [] => certain = true,
                [l] => alternatives.push(l),
                _ => {
                    let y = self.var();
                    self.and(y, &lits);
                    alternatives.push(y);
                }
            }
        }
        if certain {
            self.clauses.push(vec![x]);
        } else {
            self.or(x, &alternatives);
        }
    }

    /// `x ↔ l1 ∨ … ∨ ln`.
    fn or(&mut self, x: i64, lits: &[i64]) {
        for &l in lits {
            self.clauses.push(vec![x, -l]);
        }
        let mut forth = vec![-x];
        forth.extend_from_slice(lits);
        self.clauses.push(forth);
    }
}

/// The CNF variable of a literal (negative when negated).
fn signed(var: &FxHashMap<NodeId, i64>, l: Lit) -> i64 {
    if l.is_neg() {
        -var[&l.node()]
    } else {
        var[&l.node()]
    }
}

/// The most clauses the levels of a cyclic component may add (members × bodies).
const MAX_UNROLLED: usize = 20_000_000;

fn cnf(gp: &GroundProgram, names: &Names) -> Result<String, Vec<Diagnostic>> {
    let mut cnf = Cnf::default();
    let var: FxHashMap<NodeId, i64> = names.relevant.iter().map(|&n| (n, cnf.var())).collect();
    let lit = |l: Lit| signed(&var, l);
    for &n in &names.relevant {
        cnf.comments
            .push(format!("c var {} {}", var[&n], names.node(n)));
    }
    let mut unrolled: FxHashSet<NodeId> = FxHashSet::default();
    for scc in gp.all_components() {
        if gp.is_cyclic(&scc) {
            // A cycle through a negation has no least model to unroll.
            if let Some(d) = gp.negative_cycle(&scc, "tablog::export::negative_cycle") {
                return Err(vec![d]);
            }
            cnf.unrolled(gp, &scc, &var)?;
            unrolled.extend(scc);
        }
    }
    for &n in &names.relevant {
        let node = gp.node(n);
        match node.kind {
            NodeKind::Choice { .. } => {}
            _ if unrolled.contains(&n) => {}
            _ if node.certain => cnf.clauses.push(vec![var[&n]]),
            _ => {
                let bodies = node
                    .bodies
                    .iter()
                    .map(|&b| gp.bodies[b as usize].iter().map(|&l| lit(l)).collect());
                cnf.define(var[&n], bodies.collect());
            }
        }
    }
    for (group, members) in choice_groups(gp, &names.relevant) {
        let g = &gp.groups[group as usize];
        match g.kind {
            GroupKind::Decision => {
                for &(_, n) in &members {
                    cnf.comments
                        .push(format!("c decision {} {}", var[&n], names.node(n)));
                }
                continue;
            }
            _ if members.iter().any(|&(i, _)| g.probs[i as usize].is_nan()) => {
                let message = format!(
                    "the learnable parameter of `{}` has no start value to weigh the CNF with",
                    names.node(members[0].1)
                );
                return Err(vec![Diagnostic::new(
                    ErrorClass::InvalidValue,
                    "tablog::export::no_weight",
                    message,
                )
                .help(
                    "give a start value `t(0.5)::...`, or learn it with `tablog lfi`",
                )]);
            }
            _ => {}
        }
        if let [(index, n)] = members[..] {
            let p = g.probs[index as usize];
            cnf.weights.push((var[&n], p));
            continue;
        }
        // Head j holds when its own coin b_j does and no earlier head's coin did; b_j has the
        // probability of head j given that no earlier head holds.
        let mut earlier: Vec<i64> = Vec::new();
        let mut left = 1.0;
        for (index, n) in members {
            let p = g.probs[index as usize];
            let coin = cnf.var();
            let q = if left > 0.0 {
                (p / left).clamp(0.0, 1.0)
            } else {
                0.0
            };
            cnf.weights.push((coin, q));
            left -= p;
            let mut all = vec![coin];
            all.extend(earlier.iter().map(|b| -b));
            cnf.and(var[&n], &all);
            earlier.push(coin);
        }
    }
    for (e, value) in &gp.evidence {
        match e.lit {
            Some(l) => cnf
                .clauses
                .push(vec![if *value { lit(l) } else { -lit(l) }]),
            // Evidence on an atom without derivations: true is impossible (a variable that
            // must be both true and false, as some counters refuse the empty clause).
            None if *value => {
                let x = cnf.var();
                cnf.clauses.push(vec![x]);
                cnf.clauses.push(vec![-x]);
            }
            None => {}
        }
    }
    let mut out = String::new();
    out.push_str("c the ground program as a weighted CNF (tablog ground --format cnf)\n");
    out.push_str("c t wmc\n");
    let _ = writeln!(out, "p cnf {} {}", cnf.vars, cnf.clauses.len());
    for q in &gp.queries {
        let v = q.lit.map_or(0, lit);
        let _ = writeln!(out, "c query {v} {}", q.term);
    }
    for line in &cnf.comments {
        out.push_str(line);
        out.push('\n');
    }
    for (v, w) in &cnf.weights {
        let _ = writeln!(out, "c p weight {v} {} 0", format_float(*w));
        let _ = writeln!(out, "c p weight {} {} 0", -v, format_float(1.0 - w));
    }
    for clause in &cnf.clauses {
        for l in clause {
            let _ = write!(out, "{l} ");
        }
        out.push_str("0\n");
    }
    Ok(out)
}
