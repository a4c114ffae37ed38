//! Names of ground probabilistic choices for `mpe`, `sample` and `explain`: choice node →
//! its [`Term`], as printed.
//!
//! A choice of a probabilistic fact or annotated-disjunction fact is named after its ground head
//! (`burglary`, `c(r)`), as ProbLog names it. A choice of a clause with a body has no atom of
//! its own; it is printed `choice(LINE,INDEX,HEAD)` (the clause's source line, the head's
//! position in the clause, the ground head), which mirrors ProbLog's `choice(N,INDEX,HEAD)`
//! but with the line instead of an internal clause number.

use crate::ground::ground_program::{GroundProgram, NodeId, NodeKind};
use crate::ir::program::Program;
use crate::source::SourceMap;
use crate::term::Term;

/// The name of every choice node (`None` for the other nodes), indexed by node id.
pub fn choice_labels(
    gp: &GroundProgram,
    program: &Program,
    sources: &SourceMap,
) -> Vec<Option<Term>> {
    let mut is_rule: Vec<Option<bool>> = vec![None; program.choices.len()];
    gp.nodes
        .iter()
        .enumerate()
        .map(|(i, node)| {
            let NodeKind::Choice { group, index, .. } = node.kind else {
                return None;
            };
            let source = gp.groups[group as usize].source as usize;
            let src = program.choices.get(source)?;
            let rule = *is_rule.get_mut(source)?.get_or_insert_with(|| {
                let text = &sources.get(src.span.file).text;
                let clause = text
                    .get(src.span.start as usize..src.span.end as usize)
                    .unwrap_or("");
                clause.contains(":-") || clause.contains('←')
            });
            let head = gp.node_term(NodeId(i as u32));
            Some(if rule {
                let line = Term::Int(sources.line_of(src.span) as i64);
                Term::compound("choice", vec![line, Term::Int(index as i64), head])
            } else {
                head
            })
        })
        .collect()
}
