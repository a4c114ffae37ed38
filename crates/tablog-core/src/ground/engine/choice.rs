//! The probabilistic choice goal `'$choice'/5` that lowering puts into probabilistic
//! clauses: one choice group per ground clause instance, one leaf node per chosen head.

use super::{Cont, Engine, Halt, Res};
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::ground::ground_program::{Group, GroupKind, Lit, NodeId, NodeKind};
use crate::ground::heap::TermRef;
use crate::ir::program::ChoiceKind;
use crate::ir::term::Cell;

impl Engine<'_> {
    /// Evaluates an arithmetic probability expression.
    fn probability(&mut self, t: TermRef) -> Result<f64, Halt> {
        if !self.heap.is_ground(t) {
            let d = Diagnostic::new(
                ErrorClass::NonGroundProbabilisticClause,
                "tablog::ground::nonground_probability",
                format!(
                    "the probability `{}` of this probabilistic clause is not ground when the clause is used",
                    self.show(t)
                ),
            )
            .at(self.clause_span(), "this clause")
            .help("bind the annotation's variables in the clause's body, as in `P::a(X) :- weight(X, P).`");
            return Err(Halt::Error(Box::new(d)));
        }
        let v = crate::ground::engine::arith::eval(self, t)?;
        Ok(v.as_f64())
    }

    /// `'$choice'(Source, Index, Probs, Vars, Head)`: the probabilistic choice of a clause instance.
    pub(super) fn choice(&mut self, args: TermRef, k: Cont) -> Res {
        // Lowering writes a clause's choice source and head index; a program cannot write the
        // goal (lowering refuses it), but may build one at run time (`=..` then `call/1`).
        let int = |e: &Self, t: TermRef| match e.heap.cell(e.heap.deref(t)) {
            Cell::Int(i) => u32::try_from(i).ok(),
            _ => None,
        };
        let lowered = int(self, args).zip(int(self, args + 1)).filter(|&(s, i)| {
            self.prog
                .choices
                .get(s as usize)
                .is_some_and(|c| (i as usize) < c.heads.len())
        });
        let Some((source, index)) = lowered else {
            let d = Diagnostic::new(
                ErrorClass::UserError,
                "tablog::ground::reserved_choice",
                "'$choice'/5 is internal to tablog and cannot be called by a program",
            )
            .at(self.here(), "while grounding this clause")
            .help("write the probabilistic clause itself, e.g. `0.5::p :- body.`, instead of calling its lowered choice goal");
            return Err(Halt::Error(Box::new(d)));
        };
        let (probs_t, vars_t, head_t) = (args + 2, args + 3, args + 4);
        let kind = match self.prog.choices[source as usize].kind {
            ChoiceKind::Probabilistic => GroupKind::Probabilistic,
            ChoiceKind::Tunable => GroupKind::Tunable,
            ChoiceKind::Decision => GroupKind::Decision,
        };
        self.check_ground_choice(source, vars_t, head_t)?;
        let group = self.choice_group(source, kind, probs_t, vars_t)?;
        let p = self.gp.groups[group as usize]
            .probs
            .get(index as usize)
            .copied()
            .unwrap_or(f64::NAN);
        // A certain choice is no choice; an impossible one stays a leaf of probability 0, so
        // that its answers are reported with 0 as ProbLog reports them (`0.0::p(a).` with
        // `query(p(_))` prints `p(a): 0`).
        if kind == GroupKind::Probabilistic && p >= 1.0 {
            return k(self);
        }
        let node = self.choice_leaf(group, index, head_t)?;
        self.record_choice(node);
        self.with_lit(Lit::pos(node), k)
    }

    /// Variables the body could not bind (only under `\+` or in a collected goal) are part of
    /// the identity as variables; any other non-ground variable is an error, as in ProbLog.
    fn check_ground_choice(&self, source: u32, vars_t: TermRef, head_t: TermRef) -> Res {
        let src = &self.prog.choices[source as usize];
        let vars = self.heap.list_items(vars_t).unwrap_or_default();
        let unbound = src.must_be_ground.iter().any(|&i| {
            vars.get(i as usize)
                .is_some_and(|&v| !self.heap.is_ground(v))
        });
        if unbound || !self.heap.is_ground(head_t) {
            let shown = self.show(head_t);
            let d = Diagnostic::new(
                ErrorClass::NonGroundProbabilisticClause,
                "tablog::ground::non_ground_choice",
                format!("encountered a non-ground probabilistic clause: `{shown}`"),
            )
            .at(src.span, "this probabilistic clause")
            .help("every variable of a probabilistic clause must be bound when it is used; bind them in the body or query ground atoms");
            return Err(Halt::Error(Box::new(d)));
        }
        Ok(())
    }

    /// The choice group of this ground instance of clause `source` (identified by its
    /// variables), created with its probabilities on first use.
    fn choice_group(
        &mut self,
        source: u32,
        kind: GroupKind,
        probs_t: TermRef,
        vars_t: TermRef,
    ) -> Result<u32, Halt> {
        let gkey = self.keys.encode_seq(&self.heap, source, &[vars_t]);
        if let Some(&g) = self.group_of.get(&gkey) {
            return Ok(g);
        }
        let probs = self.group_probs(source, kind, probs_t)?;
        let vars = (kind == GroupKind::Tunable).then(|| self.keys.encode(&self.heap, vars_t));
        let g = self.gp.groups.len() as u32;
        self.gp.groups.push(Group {
            kind,
            source,
            probs,
            members: Vec::new(),
            vars,
        });
        self.group_of.insert(gkey, g);
        Ok(g)
    }

    /// The heads' probabilities of a new group (NaN for a decision or an unset tunable), each
    /// checked to lie in [0, 1] and summing to at most 1.
    fn group_probs(
        &mut self,
        source: u32,
        kind: GroupKind,
        probs_t: TermRef,
    ) -> Result<Vec<f64>, Halt> {
        let src_span = self.prog.choices[source as usize].span;
        let items = self.heap.list_items(probs_t).unwrap_or_default();
        let mut probs = Vec::with_capacity(items.len());
        for it in items {
            let d = self.heap.deref(it);
            let p = match (kind, self.heap.cell(d)) {
                (GroupKind::Decision, _) => f64::NAN,
                (GroupKind::Tunable, Cell::Ref(_)) => f64::NAN,
                _ => {
                    let p = self.probability(d)?;
                    if p.is_nan() {
                        // NaN marks an unset parameter below: a computed NaN is no probability.
                        let d = Diagnostic::new(
                            ErrorClass::InvalidValue,
                            "tablog::ground::probability_nan",
                            "the computed probability is NaN, not a number in [0, 1]",
                        )
                        .at(src_span, "computed by this clause")
                        .help("a computed probability must be a number between 0 and 1");
                        return Err(Halt::Error(Box::new(d)));
                    }
                    p
                }
            };
            if !p.is_nan() && !(0.0..=1.0 + 1e-9).contains(&p) {
                let d = Diagnostic::new(
                    ErrorClass::InvalidValue,
                    "tablog::ground::probability_range",
                    format!("probability {p} is not in [0, 1]"),
                )
                .at(src_span, "computed by this clause")
                .help("a computed probability must lie between 0 and 1");
                return Err(Halt::Error(Box::new(d)));
            }
            probs.push(if p.is_nan() { p } else { p.min(1.0) });
        }
        let total: f64 = probs.iter().filter(|p| !p.is_nan()).sum();
        if total > 1.0 + 1e-9 {
            let d = Diagnostic::new(
                ErrorClass::InvalidValue,
                "tablog::ground::ad_mass",
                format!(
                    "the probabilities of this annotated disjunction sum to {total}, more than 1"
                ),
            )
            .at(src_span, "annotated disjunction")
            .help("the heads are mutually exclusive: their probabilities may sum to at most 1");
            return Err(Halt::Error(Box::new(d)));
        }
        Ok(probs)
    }

    /// The leaf node of head `index` of a group, created on first use.
    fn choice_leaf(&mut self, group: u32, index: u32, head_t: TermRef) -> Result<NodeId, Halt> {
        if let Some(&n) = self.choice_node.get(&(group, index)) {
            return Ok(n);
        }
        let head = self.keys.encode(&self.heap, head_t);
        let n = self.new_node(NodeKind::Choice { group, index, head })?;
        self.choice_node.insert((group, index), n);
        self.gp.groups[group as usize].members.push((index, n));
        Ok(n)
    }
}
