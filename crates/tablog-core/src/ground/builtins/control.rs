//! Control builtins with commit semantics and side effects: `once/1 ignore/1 forall/2`,
//! `write/1 writeln/1 writenl/1 print/1 nl/0` (to the side channel, never the query output).

use super::Builtin;
use crate::ground::engine::{Cont, Engine, Halt, Res};
use crate::ground::heap::TermRef;
use crate::ir::symbol::sym;
use crate::ir::term::Cell;

pub const TABLE: &[(&str, u32, Builtin)] = &[
    ("forall", 2, forall),
    // ProbLog's once/1 is call/1 (every solution); the commit is `'$once'/1`.
    ("once", 1, |e, a, k| e.solve(a, k)),
    ("$once", 1, once),
    ("ignore", 1, ignore),
    ("write", 1, |e, a, k| write(e, a, k, false)),
    ("print", 1, |e, a, k| write(e, a, k, false)),
    ("writeln", 1, |e, a, k| write(e, a, k, true)),
    // ProbLog's name for writeln/1.
    ("writenl", 1, |e, a, k| write(e, a, k, true)),
    ("nl", 0, |e, _, k| {
        e.output.push('\n');
        k(e)
    }),
];

/// `forall(C, A)` is `\+ (C, \+ A)`, as in ProbLog: correct for probabilistic goals too.
fn forall(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let inner = e.heap.compound(sym::NOT_PROVABLE, &[args + 1]);
    let both = e.heap.compound(sym::COMMA, &[args, inner]);
    let goal = e.heap.compound(sym::NOT_PROVABLE, &[both]);
    e.solve(goal, k)
}

fn once(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let tag = e.fresh_tag();
    match e.solve(args, &mut |e: &mut Engine| {
        k(e)?;
        Err(Halt::Commit(tag))
    }) {
        Err(Halt::Commit(t)) if t == tag => Ok(()),
        other => other,
    }
}

fn ignore(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let tag = e.fresh_tag();
    let mut found = false;
    match e.solve(args, &mut |e: &mut Engine| {
        found = true;
        k(e)?;
        Err(Halt::Commit(tag))
    }) {
        Err(Halt::Commit(t)) if t == tag => Ok(()),
        Ok(()) if !found => k(e),
        other => other,
    }
}

fn write(e: &mut Engine, args: TermRef, k: Cont, newline: bool) -> Res {
    let d = e.heap.deref(args);
    let text = match e.heap.cell(d) {
        Cell::Atom(a) | Cell::Str(a) => e.name(a).to_string(),
        _ => e.show(d),
    };
    e.output.push_str(&text);
    if newline {
        e.output.push('\n');
    }
    k(e)
}
