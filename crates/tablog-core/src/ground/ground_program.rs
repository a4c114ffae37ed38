//! The relevant ground program: an AND/OR graph over ground atoms and probabilistic choices.
//!
//! Every node is an OR of bodies; a body is an AND of literals (a node and a sign). Choice
//! nodes are the leaves: one per ground instance of a probabilistic fact, clause or AD head,
//! or decision. Cycles between atoms are allowed (positive recursion); negation only points
//! to nodes that do not depend on the negating atom (stratification is checked by the grounder).

use super::heap::{KeyId, KeyStore};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::symbol::Interner;
use crate::source::Span;
use crate::term::Term;
use rustc_hash::{FxHashMap, FxHashSet};
use std::fmt::Write;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

/// A signed node reference: `node << 1 | negated`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Lit(pub u32);

impl Lit {
    pub fn pos(n: NodeId) -> Lit {
        Lit(n.0 << 1)
    }
    pub fn neg(n: NodeId) -> Lit {
        Lit(n.0 << 1 | 1)
    }
    pub fn node(self) -> NodeId {
        NodeId(self.0 >> 1)
    }
    pub fn is_neg(self) -> bool {
        self.0 & 1 == 1
    }
    pub fn negate(self) -> Lit {
        Lit(self.0 ^ 1)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    /// A derived ground atom (its key in [`GroundProgram::keys`]).
    Atom(KeyId),
    /// Head `index` of choice group `group`; `head` is the ground head atom it makes true.
    Choice { group: u32, index: u32, head: KeyId },
    /// An auxiliary disjunction (the goal of a negation `\+ G` with several answers).
    Aux,
}

/// The bodies of a node (see [`Node::bodies`]).
pub type Bodies = smallvec::SmallVec<[u32; 2]>;

#[derive(Clone, Debug)]
pub struct Node {
    pub kind: NodeKind,
    /// OR of these bodies (indices into [`GroundProgram::bodies`]); empty for choices. Most
    /// atoms have one or two, kept inline (no allocation per node: closure_3200 has 10M).
    pub bodies: Bodies,
    /// True once an empty body (an unconditional derivation) is known.
    pub certain: bool,
}

/// What kind of variable a choice group is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GroupKind {
    Probabilistic,
    Tunable,
    Decision,
}

/// One ground instance of a probabilistic clause or AD: mutually exclusive heads.
#[derive(Clone, Debug)]
pub struct Group {
    pub kind: GroupKind,
    /// Index into the program's choice sources.
    pub source: u32,
    /// Probability of every head of the AD (NaN for decisions and unset tunables).
    pub probs: Vec<f64>,
    /// The choice node of each head that occurs in the ground program.
    pub members: Vec<(u32, NodeId)>,
    /// For a tunable group, the ground instance's variable list (the source's
    /// `var_names`, bound): learning reads a parameter's key from it.
    pub vars: Option<KeyId>,
}

/// A group's outcome where none of its heads holds (a head not in the ground program counts
/// as none too).
pub const NO_HEAD: u32 = u32::MAX;

impl Group {
    /// The probability of `head`: a head index, or [`NO_HEAD`].
    pub fn outcome_probability(&self, head: u32) -> f64 {
        if head == NO_HEAD {
            let drawn: f64 = self
                .members
                .iter()
                .map(|&(i, _)| self.probs[i as usize])
                .sum();
            (1.0 - drawn).max(0.0)
        } else {
            self.probs[head as usize]
        }
    }

    /// The group's outcomes: the heads in the ground program in order, then [`NO_HEAD`].
    pub fn outcomes(&self) -> impl Iterator<Item = u32> + '_ {
        self.members
            .iter()
            .map(|&(i, _)| i)
            .chain(std::iter::once(NO_HEAD))
    }

    /// The outcome a uniform draw `u` in [0, 1) picks (the heads in order, then none), and
    /// its probability.
    pub fn pick(&self, u: f64) -> (u32, f64) {
        let mut acc = 0.0;
        for &(index, _) in &self.members {
            let p = self.probs[index as usize];
            acc += p;
            if u < acc {
                return (index, p);
            }
        }
        (NO_HEAD, (1.0 - acc).max(0.0))
    }
}

/// A query or evidence atom after grounding.
#[derive(Clone, Debug)]
pub struct Target {
    /// The ground atom (`\+(A)` for a negated query); variables left in a certain answer are
    /// named `X<n>` as ProbLog names them.
    pub term: Term,
    /// `None` when the atom has no derivation at all (probability 0).
    pub lit: Option<Lit>,
    pub span: Span,
}

#[derive(Default)]
pub struct GroundProgram {
    /// Encoded ground atoms, and the names needed to print them.
    pub keys: KeyStore,
    pub interner: Interner,
    pub nodes: Vec<Node>,
    pub bodies: Vec<Box<[Lit]>>,
    pub groups: Vec<Group>,
    pub queries: Vec<Target>,
    /// Evidence atoms with their observed value.
    pub evidence: Vec<(Target, bool)>,
    /// DTProbLog utilities: the rewarded literal (its atom and sign) and the reward.
    pub utilities: Vec<Utility>,
    /// Strategy constraints: `ensure_true` (must hold, `true`) and `ensure_false` (`false`).
    pub constraints: Vec<(Target, bool)>,
    /// The node of each ground call's answer, as its consumers use it: the atom's own
    /// derivations (an atom can also be the answer of more general calls, with nodes of their
    /// own).
    pub ground_calls: FxHashMap<KeyId, NodeId>,
    /// What each table called and which choices it reached, when grounding was asked to
    /// record it (learning).
    pub call_graph: Option<CallGraph>,
}

impl Target {
    /// The atom as tablog prints it (`\+a` for a negated query).
    pub fn name(&self) -> String {
        self.term.to_string()
    }
}

/// `utility(Literal, Reward)`: `Reward` is earned in the worlds where the literal holds.
#[derive(Clone, Debug)]
pub struct Utility {
    pub target: Target,
    /// False for a negated literal (`utility(\+a, R)`).
    pub positive: bool,
    pub reward: f64,
}

impl GroundProgram {
    pub fn node(&self, n: NodeId) -> &Node {
        &self.nodes[n.0 as usize]
    }

    /// Name of a node for dumps and messages.
    pub fn node_name(&self, n: NodeId) -> String {
        match &self.node(n).kind {
            NodeKind::Atom(key) => self.key_name(*key),
            NodeKind::Choice { head, .. } => self.key_name(*head),
            NodeKind::Aux => format!("aux{}", n.0),
        }
    }

    /// Prints an encoded term as ProbLog would.
    pub fn key_name(&self, key: KeyId) -> String {
        self.keys.show(key, &self.interner)
    }

    /// An encoded term as an owned [`Term`] (variables named `X1`, `X2`, ...).
    pub fn key_term(&self, key: KeyId) -> Term {
        self.keys
            .term(key, &self.interner, &|n| format!("X{}", n + 1))
    }

    /// The term of a node: its atom, a choice's head, `aux<id>` for an auxiliary node.
    pub fn node_term(&self, n: NodeId) -> Term {
        match &self.node(n).kind {
            NodeKind::Atom(key) => self.key_term(*key),
            NodeKind::Choice { head, .. } => self.key_term(*head),
            NodeKind::Aux => Term::atom(format!("aux{}", n.0)),
        }
    }

    /// The node of a ground `term` called as a goal, if the program made that call.
    pub fn atom_node(&self, term: &Term) -> Option<NodeId> {
        let key = self.keys.find(term, &self.interner)?;
        self.ground_calls.get(&key).copied()
    }

    fn lit_name(&self, l: Lit) -> String {
        let name = match self.node(l.node()).kind {
            // A choice is named after its head; its id tells it apart from the derived atom.
            NodeKind::Choice { .. } => format!("{}#{}", self.node_name(l.node()), l.node().0),
            _ => self.node_name(l.node()),
        };
        if l.is_neg() {
            format!("\\+{name}")
        } else {
            name
        }
    }

    /// Every requested target: evidence first, then queries, utilities and constraints.
    pub fn targets(&self) -> impl Iterator<Item = &Target> {
        self.evidence
            .iter()
            .map(|(t, _)| t)
            .chain(self.queries.iter())
            .chain(self.utilities.iter().map(|u| &u.target))
            .chain(self.constraints.iter().map(|(t, _)| t))
    }

    /// Strongly connected components of all relevant derived nodes, dependencies first: the
    /// evaluation order of the compiler, [`crate::sample`] and [`crate::explain`].
    pub fn all_components(&self) -> Vec<Vec<NodeId>> {
        self.components(&vec![false; self.nodes.len()])
    }

    /// Strongly connected components of the relevant derived nodes outside `pruned`,
    /// dependencies first (Tarjan).
    pub fn components(&self, pruned: &[bool]) -> Vec<Vec<NodeId>> {
        let gp = self;
        let relevant = gp.relevant_nodes();
        let n = gp.nodes.len();
        let mut index = vec![u32::MAX; n];
        let mut low = vec![0u32; n];
        let mut on_stack = vec![false; n];
        let mut stack = Vec::new();
        let mut out = Vec::new();
        let mut counter = 0u32;
        let succ = |v: NodeId| -> Vec<NodeId> {
            let node = gp.node(v);
            let mut s: Vec<NodeId> = node
                .bodies
                .iter()
                .flat_map(|&b| gp.bodies[b as usize].iter().map(|l| l.node()))
                .collect();
            s.retain(|m| {
                !matches!(gp.node(*m).kind, NodeKind::Choice { .. }) && !pruned[m.0 as usize]
            });
            s
        };
        for &root in &relevant {
            if index[root.0 as usize] != u32::MAX
                || matches!(gp.node(root).kind, NodeKind::Choice { .. })
                || pruned[root.0 as usize]
            {
                continue;
            }
            let mut call: Vec<(NodeId, Vec<NodeId>, usize)> = vec![(root, succ(root), 0)];
            index[root.0 as usize] = counter;
            low[root.0 as usize] = counter;
            counter += 1;
            stack.push(root);
            on_stack[root.0 as usize] = true;
            while let Some((v, succs, i)) = call.last_mut() {
                let v = *v;
                if *i < succs.len() {
                    let w = succs[*i];
                    *i += 1;
                    if index[w.0 as usize] == u32::MAX {
                        index[w.0 as usize] = counter;
                        low[w.0 as usize] = counter;
                        counter += 1;
                        stack.push(w);
                        on_stack[w.0 as usize] = true;
                        let s = succ(w);
                        call.push((w, s, 0));
                    } else if on_stack[w.0 as usize] {
                        low[v.0 as usize] = low[v.0 as usize].min(index[w.0 as usize]);
                    }
                } else {
                    call.pop();
                    if let Some((parent, _, _)) = call.last() {
                        low[parent.0 as usize] = low[parent.0 as usize].min(low[v.0 as usize]);
                    }
                    if low[v.0 as usize] == index[v.0 as usize] {
                        let mut comp = Vec::new();
                        loop {
                            let w = stack.pop().expect("Tarjan stack holds the component");
                            on_stack[w.0 as usize] = false;
                            comp.push(w);
                            if w == v {
                                break;
                            }
                        }
                        // Popped deepest-first: evaluating in this order lets one Gauss-Seidel pass
                        // carry new derivations along a whole dependency chain.
                        out.push(comp);
                    }
                }
            }
        }
        out
    }

    /// The error for a negation inside the cycle `scc` (such a component has no least model),
    /// if one of its members' bodies negates a member; `code` names the stage that found it.
    pub fn negative_cycle(&self, scc: &[NodeId], code: &'static str) -> Option<Diagnostic> {
        if !self.is_cyclic(scc) {
            return None;
        }
        let members: rustc_hash::FxHashSet<NodeId> = scc.iter().copied().collect();
        for &n in scc {
            for &b in &self.node(n).bodies {
                let negated = self.bodies[b as usize]
                    .iter()
                    .find(|l| l.is_neg() && members.contains(&l.node()));
                if let Some(l) = negated {
                    let message = format!(
                        "negative cycle between {} and {}",
                        self.node_name(n),
                        self.node_name(l.node())
                    );
                    return Some(Diagnostic::new(ErrorClass::NegativeCycle, code, message));
                }
            }
        }
        None
    }

    /// Whether a strongly connected component of the dependency graph is a cycle: more than
    /// one node, or one node with itself in a body.
    pub fn is_cyclic(&self, scc: &[NodeId]) -> bool {
        match scc {
            [n] => self
                .node(*n)
                .bodies
                .iter()
                .any(|&b| self.bodies[b as usize].iter().any(|l| l.node() == *n)),
            _ => scc.len() > 1,
        }
    }

    /// The relevant choice nodes (ascending) and their groups (ascending, once each).
    pub fn relevant_choices(&self) -> (Vec<NodeId>, Vec<u32>) {
        let choices: Vec<NodeId> = self
            .relevant_nodes()
            .into_iter()
            .filter(|&n| matches!(self.node(n).kind, NodeKind::Choice { .. }))
            .collect();
        let mut groups: Vec<u32> = choices
            .iter()
            .filter_map(|&n| match self.node(n).kind {
                NodeKind::Choice { group, .. } => Some(group),
                _ => None,
            })
            .collect();
        groups.sort_unstable();
        groups.dedup();
        (choices, groups)
    }

    /// Whether worlds of the program can be evaluated one by one without a circuit (the
    /// sampler, the anytime bounds): every group in `groups` needs a probability (a decision
    /// needs a strategy: "`d` is a decision: {needs} a strategy"; a learnable parameter a
    /// start value), and no component may be a cycle through a negation (no least model).
    /// `codes` are the caller's for the two errors.
    pub fn check_worlds(
        &self,
        groups: &[u32],
        components: &[Vec<NodeId>],
        needs: &str,
        codes: (&'static str, &'static str),
    ) -> Result<(), Vec<Diagnostic>> {
        for &g in groups {
            let group = &self.groups[g as usize];
            let Some(&(_, node)) = group.members.first() else {
                continue;
            };
            let (message, help) = match group.kind {
                GroupKind::Decision => (
                    format!(
                        "`{}` is a decision: {needs} a strategy",
                        self.node_name(node)
                    ),
                    "run `tablog dt FILE` to find the best strategy",
                ),
                _ if group
                    .members
                    .iter()
                    .any(|&(i, _)| group.probs.get(i as usize).is_none_or(|p| p.is_nan())) =>
                {
                    (
                        format!(
                            "the learnable parameter of `{}` has no start value",
                            self.node_name(node)
                        ),
                        "give a start value `t(0.5)::...`, or learn it with `tablog lfi`",
                    )
                }
                _ => continue,
            };
            return Err(vec![Diagnostic::new(
                ErrorClass::InvalidValue,
                codes.0,
                message,
            )
            .help(help)]);
        }
        for scc in components {
            if let Some(d) = self.negative_cycle(scc, codes.1) {
                return Err(vec![d]);
            }
        }
        Ok(())
    }

    /// The cone of `roots`: which nodes they reach (per node), and the choice groups among
    /// those, ascending.
    pub fn cone(&self, roots: impl IntoIterator<Item = NodeId>) -> (Vec<bool>, Vec<u32>) {
        let mut inside = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = roots.into_iter().collect();
        let mut groups = Vec::new();
        while let Some(v) = stack.pop() {
            if std::mem::replace(&mut inside[v.0 as usize], true) {
                continue;
            }
            let node = self.node(v);
            if let NodeKind::Choice { group, .. } = node.kind {
                groups.push(group);
            }
            for &b in &node.bodies {
                stack.extend(self.bodies[b as usize].iter().map(|l| l.node()));
            }
        }
        groups.sort_unstable();
        groups.dedup();
        (inside, groups)
    }

    /// Nodes reachable from the requested targets, in ascending id order.
    pub fn relevant_nodes(&self) -> Vec<NodeId> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<NodeId> = self
            .targets()
            .filter_map(|t| t.lit.map(Lit::node))
            .collect();
        while let Some(n) = stack.pop() {
            if std::mem::replace(&mut seen[n.0 as usize], true) {
                continue;
            }
            for &b in &self.node(n).bodies {
                for l in self.bodies[b as usize].iter() {
                    stack.push(l.node());
                }
            }
        }
        (0..self.nodes.len() as u32)
            .filter(|&i| seen[i as usize])
            .map(NodeId)
            .collect()
    }

    /// A readable listing (the `--dump ground` printer).
    pub fn dump(&self) -> String {
        let mut out = String::new();
        for n in self.relevant_nodes() {
            let node = self.node(n);
            match &node.kind {
                NodeKind::Choice { group, index, .. } => {
                    let g = &self.groups[*group as usize];
                    let p = g.probs.get(*index as usize).copied().unwrap_or(f64::NAN);
                    let kind = match g.kind {
                        GroupKind::Decision => "?".to_string(),
                        _ => format!("{p}"),
                    };
                    let _ = writeln!(out, "{}: {}::{}#{}", n.0, kind, self.node_name(n), n.0);
                }
                _ => {
                    for &b in &node.bodies {
                        let body = &self.bodies[b as usize];
                        let lits: Vec<String> = body.iter().map(|&l| self.lit_name(l)).collect();
                        if lits.is_empty() {
                            let _ = writeln!(out, "{}: {}.", n.0, self.node_name(n));
                        } else {
                            let _ = writeln!(
                                out,
                                "{}: {} :- {}.",
                                n.0,
                                self.node_name(n),
                                lits.join(", ")
                            );
                        }
                    }
                }
            }
        }
        for q in &self.queries {
            let _ = writeln!(out, "query({}).", q.term);
        }
        for (e, v) in &self.evidence {
            let _ = writeln!(out, "evidence({}, {}).", e.term, v);
        }
        for u in &self.utilities {
            let sign = if u.positive { "" } else { "\\+" };
            let _ = writeln!(out, "utility({sign}{}, {}).", u.target.term, u.reward);
        }
        for (c, v) in &self.constraints {
            let which = if *v { "must hold" } else { "must fail" };
            let _ = writeln!(out, "% strategy constraint: {} {which}", c.term);
        }
        out
    }
}

/// What a grounding called, for learning (see `ground/engine/call_graph.rs`).
#[derive(Clone, Debug, Default)]
pub struct CallGraph {
    /// Per table: the tables its evaluation called (sorted, without repeats once grounding
    /// ends).
    pub callees: Vec<Vec<u32>>,
    /// Per table: the choice leaves its evaluation reached.
    pub choices: Vec<Vec<NodeId>>,
    /// The table of each query target, in `GroundProgram::queries` order (`None` for a
    /// builtin or control construct queried directly).
    pub query_tables: Vec<Option<u32>>,
    /// The tables being evaluated, innermost last (while grounding).
    pub(crate) running: Vec<u32>,
}

impl CallGraph {
    /// The choice leaves touched by evaluating the given tables and everything they called.
    pub fn touched(&self, roots: &[u32]) -> FxHashSet<NodeId> {
        let mut seen = vec![false; self.callees.len()];
        let mut stack: Vec<u32> = roots.to_vec();
        let mut out = FxHashSet::default();
        while let Some(t) = stack.pop() {
            let Some(slot) = seen.get_mut(t as usize) else {
                continue;
            };
            if std::mem::replace(slot, true) {
                continue;
            }
            out.extend(self.choices[t as usize].iter().copied());
            stack.extend(self.callees[t as usize].iter().copied());
        }
        out
    }

    pub(crate) fn slot(&mut self, t: u32) {
        let n = t as usize + 1;
        if self.callees.len() < n {
            self.callees.resize_with(n, Vec::new);
            self.choices.resize_with(n, Vec::new);
        }
    }

    /// Sorts and deduplicates the lists (a table re-run to its fixpoint repeats its calls).
    pub(crate) fn finish(&mut self) {
        for list in &mut self.callees {
            list.sort_unstable();
            list.dedup();
        }
        for list in &mut self.choices {
            list.sort_unstable();
            list.dedup();
        }
    }
}
