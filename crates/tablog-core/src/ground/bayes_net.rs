//! The ground program as a Bayesian network (`tablog bn`, ProbLog's `bn` mode):
//! [`GroundProgram`] (its relevant, acyclic part) → Hugin `.net`, GeNIe `.xdsl`, UAI 2008 or
//! DOT text.
//!
//! Each choice group is a root variable (true/false for one head, else one state per head
//! and `none`); each derived atom is a true/false variable whose table is the OR of its
//! bodies, a body of several literals an AND variable of its own. A node with more than
//! [`FAN_IN`] conditions is split into a tree of such variables, so no table grows past a few
//! thousand entries. Evidence and queries are not part of a network: they are listed in
//! comments where the format has them.

use super::ground_program::{GroundProgram, Lit, NodeId};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ir::pretty::format_float;
use rustc_hash::{FxHashMap, FxHashSet};
use std::fmt::Write;

/// The formats of [`bayes_net`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NetFormat {
    Hugin,
    Xdsl,
    Uai,
    Dot,
}

/// The most conditions one variable's table depends on.
const FAN_IN: usize = 8;

/// A variable of the network, after its parents (the list is in topological order).
struct Var {
    name: String,
    states: Vec<String>,
    parents: Vec<usize>,
    /// `P(state | parents)`, the parents' assignments in order with the last parent fastest,
    /// the variable's own states fastest of all.
    table: Vec<f64>,
}

/// `parent == value` (or `!=` when not `positive`).
#[derive(Clone, Copy, PartialEq)]
struct Condition {
    var: usize,
    value: usize,
    positive: bool,
}

#[derive(Default)]
struct Net {
    vars: Vec<Var>,
}

impl Net {
    fn add(&mut self, var: Var) -> usize {
        self.vars.push(var);
        self.vars.len() - 1
    }

    /// A true/false variable that is the AND (`all`) or OR of `conditions`, split into a tree
    /// when they are many; its name is `name`, its helpers' `name_1`, `name_2`, ....
    fn gate(
        &mut self,
        name: &str,
        conditions: &[Condition],
        all: bool,
        helpers: &mut u32,
    ) -> usize {
        if conditions.len() > FAN_IN {
            let parts: Vec<Condition> = conditions
                .chunks(FAN_IN)
                .map(|chunk| {
                    *helpers += 1;
                    // `__` never occurs in an identifier, so helpers cannot clash with atoms.
                    let helper = format!("{name}__{helpers}");
                    let var = self.gate(&helper, chunk, all, helpers);
                    Condition {
                        var,
                        value: 1,
                        positive: true,
                    }
                })
                .collect();
            return self.gate(name, &parts, all, helpers);
        }
        let mut parents: Vec<usize> = conditions.iter().map(|c| c.var).collect();
        parents.sort_unstable();
        parents.dedup();
        let sizes: Vec<usize> = parents.iter().map(|&p| self.vars[p].states.len()).collect();
        let rows: usize = sizes.iter().product();
        let mut table = Vec::with_capacity(rows * 2);
        let mut assignment = vec![0usize; parents.len()];
        for _ in 0..rows {
            let holds = |c: &Condition| {
                let k = parents.binary_search(&c.var).expect("a parent");
                (assignment[k] == c.value) == c.positive
            };
            let value = if all {
                conditions.iter().all(holds)
            } else {
                conditions.iter().any(holds)
            };
            table.extend(if value { [0.0, 1.0] } else { [1.0, 0.0] });
            for k in (0..assignment.len()).rev() {
                assignment[k] += 1;
                if assignment[k] < sizes[k] {
                    break;
                }
                assignment[k] = 0;
            }
        }
        self.add(Var {
            name: name.to_string(),
            states: vec!["false".into(), "true".into()],
            parents,
            table,
        })
    }
}

/// The relevant ground program of `gp` as a Bayesian network in `format`.
pub fn bayes_net(gp: &GroundProgram, format: NetFormat) -> Result<String, Vec<Diagnostic>> {
    let (net, notes) = build(gp)?;
    Ok(match format {
        NetFormat::Hugin => hugin(&net, &notes),
        NetFormat::Xdsl => xdsl(&net, &notes),
        NetFormat::Uai => uai(&net),
        NetFormat::Dot => dot(&net, &notes),
    })
}

fn refuse(code: &'static str, message: String, help: &str) -> Vec<Diagnostic> {
    vec![Diagnostic::new(ErrorClass::UnsupportedFeature, code, message).help(help.to_string())]
}

/// The network, and the evidence and queries as notes (`evidence alarm = true`).
fn build(gp: &GroundProgram) -> Result<(Net, Vec<String>), Vec<Diagnostic>> {
    let relevant = gp.relevant_nodes();
    let inside: FxHashSet<NodeId> = relevant.iter().copied().collect();
    let components = gp.all_components();
    super::export::refuse_cycles(
        gp,
        &components,
        "tablog::export::cyclic_bn",
        "a Bayesian network cannot hold it",
        "`tablog ground --format pl` or `--format dot` keep cycles",
    )?;
    let groups = super::export::choice_groups(gp, &relevant);
    // A decision needs a strategy and a learnable parameter a start value, as for sampling.
    let group_ids: Vec<u32> = groups.iter().map(|&(g, _)| g).collect();
    gp.check_worlds(
        &group_ids,
        &[],
        "a Bayesian network needs",
        ("tablog::export::bn_weight", "tablog::export::bn_weight"),
    )?;
    let mut net = Net::default();
    let mut names: FxHashSet<String> = FxHashSet::default();
    let mut unique = |text: &str| unique_name(&mut names, text);
    // Choice groups: one root variable each; a choice node is the condition on its state.
    let mut condition: FxHashMap<NodeId, Condition> = FxHashMap::default();
    // The true/false choice variables no atom has named yet.
    let mut choice_vars: FxHashSet<usize> = FxHashSet::default();
    for (group, members) in groups {
        let g = &gp.groups[group as usize];
        let first = gp.node_name(members[0].1);
        let probs: Vec<f64> = members.iter().map(|&(i, _)| g.probs[i as usize]).collect();
        let none = (1.0 - probs.iter().sum::<f64>()).max(0.0);
        let var = if let [p] = probs[..] {
            let name = unique(&format!("c{group}_{}", identifier(&first)));
            net.add(Var {
                name,
                states: vec!["false".into(), "true".into()],
                parents: Vec::new(),
                table: vec![1.0 - p, p],
            })
        } else {
            // One state per head and `none`, each named once (`v(1)` and `v(-1)` are both
            // `v_1` as identifiers).
            let mut taken = FxHashSet::default();
            let heads = members.iter().map(|&(_, n)| identifier(&gp.node_name(n)));
            let states: Vec<String> = heads
                .chain(std::iter::once("none".to_string()))
                .map(|state| unique_name(&mut taken, &state))
                .collect();
            let mut table = probs.clone();
            table.push(none);
            net.add(Var {
                name: unique(&format!("c{group}")),
                states,
                parents: Vec::new(),
                table,
            })
        };
        let binary = probs.len() == 1;
        if binary {
            choice_vars.insert(var);
        }
        for (k, &(_, n)) in members.iter().enumerate() {
            let value = if binary { 1 } else { k };
            condition.insert(
                n,
                Condition {
                    var,
                    value,
                    positive: true,
                },
            );
        }
    }
    // Derived atoms, dependencies first.
    for scc in &components {
        for &n in scc {
            if !inside.contains(&n) || condition.contains_key(&n) {
                continue;
            }
            let node = gp.node(n);
            let name = unique(&identifier(&gp.node_name(n)));
            let mut helpers = 0;
            // Components come dependencies first, so every literal's node has its variable.
            let lit = |l: Lit, condition: &FxHashMap<NodeId, Condition>| {
                let c = condition.get(&l.node()).copied().ok_or_else(|| {
                    refuse(
                        "tablog::export::bn_order",
                        format!("`{}` is used before it is defined", gp.node_name(l.node())),
                        "export the program with `tablog ground` instead",
                    )
                })?;
                Ok::<_, Vec<Diagnostic>>(Condition {
                    positive: c.positive != l.is_neg(),
                    ..c
                })
            };
            let certain = node.certain
                || node
                    .bodies
                    .iter()
                    .any(|&b| gp.bodies[b as usize].is_empty());
            let mut alternatives = Vec::new();
            if let ([b], false) = (&node.bodies[..], certain) {
                // One body of several literals: the atom is their AND.
                let lits = &gp.bodies[*b as usize];
                if lits.len() > 1 {
                    let conditions =
                        lits.iter()
                            .map(|&l| lit(l, &condition))
                            .collect::<Result<Vec<Condition>, _>>()?;
                    let var = net.gate(&name, &conditions, true, &mut helpers);
                    condition.insert(
                        n,
                        Condition {
                            var,
                            value: 1,
                            positive: true,
                        },
                    );
                    continue;
                }
            }
            if !certain {
                for &b in &node.bodies {
                    match &gp.bodies[b as usize][..] {
                        [l] => alternatives.push(lit(*l, &condition)?),
                        lits => {
                            helpers += 1;
                            let conditions = lits
                                .iter()
                                .map(|&l| lit(l, &condition))
                                .collect::<Result<Vec<Condition>, _>>()?;
                            let and_name = format!("{name}__{helpers}");
                            let and = net.gate(&and_name, &conditions, true, &mut helpers);
                            alternatives.push(Condition {
                                var: and,
                                value: 1,
                                positive: true,
                            });
                        }
                    }
                }
            }
            // An atom that is one other variable (a fact's atom, `a :- b.`) is that variable,
            // which takes the atom's name if it is a choice's.
            if let [c] = alternatives[..] {
                if !certain && c.positive && c.value == 1 && net.vars[c.var].states.len() == 2 {
                    if choice_vars.remove(&c.var) {
                        net.vars[c.var].name = name;
                    }
                    condition.insert(
                        n,
                        Condition {
                            var: c.var,
                            value: 1,
                            positive: true,
                        },
                    );
                    continue;
                }
            }
            let var = if certain {
                net.add(Var {
                    name,
                    states: vec!["false".into(), "true".into()],
                    parents: Vec::new(),
                    table: vec![0.0, 1.0],
                })
            } else {
                net.gate(&name, &alternatives, false, &mut helpers)
            };
            condition.insert(
                n,
                Condition {
                    var,
                    value: 1,
                    positive: true,
                },
            );
        }
    }
    let mut notes = Vec::new();
    let var_of = |l: Lit| {
        condition
            .get(&l.node())
            .map(|c| net.vars[c.var].name.as_str())
    };
    for (e, value) in &gp.evidence {
        if let Some(name) = e.lit.and_then(var_of) {
            let holds = *value != e.lit.is_some_and(Lit::is_neg);
            notes.push(format!("evidence {name} = {holds}"));
        }
    }
    for q in &gp.queries {
        if let Some(name) = q.lit.and_then(var_of) {
            let sign = if q.lit.is_some_and(Lit::is_neg) {
                "not "
            } else {
                ""
            };
            notes.push(format!("query {} ({sign}{name})", q.term));
        }
    }
    Ok((net, notes))
}

/// `text`, or `text_2`, `text_3`, ... : the first not in `taken`, which it joins.
fn unique_name(taken: &mut FxHashSet<String>, text: &str) -> String {
    let mut name = text.to_string();
    let mut k = 1;
    while !taken.insert(name.clone()) {
        k += 1;
        name = format!("{text}_{k}");
    }
    name
}

/// A name made of letters, digits and `_` that starts with a letter (`p(a,1)` → `p_a_1`).
fn identifier(text: &str) -> String {
    let mut out = String::new();
    for c in text.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    let out = out.trim_end_matches('_').to_string();
    match out.chars().next() {
        Some(c) if c.is_ascii_alphabetic() => out,
        _ => format!("v_{out}"),
    }
}

/// The table's rows: one slice of the variable's states per parent assignment.
fn rows(var: &Var) -> impl Iterator<Item = &[f64]> {
    var.table.chunks(var.states.len())
}

fn numbers(row: &[f64]) -> String {
    row.iter()
        .map(|&p| format_float(p))
        .collect::<Vec<_>>()
        .join(" ")
}

fn hugin(net: &Net, notes: &[String]) -> String {
    let mut out = String::from("% the ground program as a Bayesian network (tablog bn)\n");
    for note in notes {
        let _ = writeln!(out, "% {note}");
    }
    out.push_str("net\n{\n}\n");
    for v in &net.vars {
        let states: Vec<String> = v.states.iter().map(|s| format!("\"{s}\"")).collect();
        let _ = writeln!(
            out,
            "node {}\n{{\n  label = \"{}\";\n  states = ({});\n}}",
            v.name,
            v.name,
            states.join(" ")
        );
    }
    for v in &net.vars {
        let parents: Vec<&str> = v
            .parents
            .iter()
            .map(|&p| net.vars[p].name.as_str())
            .collect();
        let head = if parents.is_empty() {
            v.name.clone()
        } else {
            format!("{} | {}", v.name, parents.join(" "))
        };
        // Nested by parent, the first parent outermost, the variable's states innermost.
        let sizes: Vec<usize> = v
            .parents
            .iter()
            .map(|&p| net.vars[p].states.len())
            .collect();
        let mut data = String::new();
        for (r, row) in rows(v).enumerate() {
            let mut stride = 1;
            for &s in sizes.iter().rev() {
                if r % (stride * s) == 0 {
                    data.push('(');
                }
                stride *= s;
            }
            let _ = write!(data, "({})", numbers(row));
            let mut stride = 1;
            for &s in sizes.iter().rev() {
                if (r + 1) % (stride * s) == 0 {
                    data.push(')');
                }
                stride *= s;
            }
            data.push(' ');
        }
        let _ = writeln!(
            out,
            "potential ({head})\n{{\n  data = {};\n}}",
            data.trim_end()
        );
    }
    out
}

fn xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn xdsl(net: &Net, notes: &[String]) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str("<!-- the ground program as a Bayesian network (tablog bn) -->\n");
    for note in notes {
        let _ = writeln!(out, "<!-- {} -->", xml(note).replace("--", "- -"));
    }
    out.push_str("<smile version=\"1.0\" id=\"tablog\" numsamples=\"1000\">\n  <nodes>\n");
    for v in &net.vars {
        let _ = writeln!(out, "    <cpt id=\"{}\">", v.name);
        for s in &v.states {
            let _ = writeln!(out, "      <state id=\"{s}\" />");
        }
        if !v.parents.is_empty() {
            let parents: Vec<&str> = v
                .parents
                .iter()
                .map(|&p| net.vars[p].name.as_str())
                .collect();
            let _ = writeln!(out, "      <parents>{}</parents>", parents.join(" "));
        }
        let _ = writeln!(
            out,
            "      <probabilities>{}</probabilities>",
            numbers(&v.table)
        );
        out.push_str("    </cpt>\n");
    }
    out.push_str("  </nodes>\n</smile>\n");
    out
}

fn uai(net: &Net) -> String {
    let mut out = String::from("BAYES\n");
    let _ = writeln!(out, "{}", net.vars.len());
    let sizes: Vec<String> = net
        .vars
        .iter()
        .map(|v| v.states.len().to_string())
        .collect();
    let _ = writeln!(out, "{}", sizes.join(" "));
    let _ = writeln!(out, "{}", net.vars.len());
    for (i, v) in net.vars.iter().enumerate() {
        let mut scope: Vec<String> = v.parents.iter().map(usize::to_string).collect();
        scope.push(i.to_string());
        let _ = writeln!(out, "{} {}", scope.len(), scope.join(" "));
    }
    for v in &net.vars {
        let _ = writeln!(out, "\n{}", v.table.len());
        for row in rows(v) {
            let _ = writeln!(out, " {}", numbers(row));
        }
    }
    out
}

fn dot(net: &Net, notes: &[String]) -> String {
    let mut out = String::from("// the ground program as a Bayesian network (tablog bn)\n");
    for note in notes {
        let _ = writeln!(out, "// {note}");
    }
    out.push_str("digraph bn {\n");
    for v in &net.vars {
        let _ = writeln!(out, "  {} [label=\"{}\"];", v.name, v.name);
        for &p in &v.parents {
            let _ = writeln!(out, "  {} -> {};", net.vars[p].name, v.name);
        }
    }
    out.push_str("}\n");
    out
}
