//! Control builtins with commit semantics and side effects: `once/1 ignore/1 forall/2`,
//! `write/1-9 writeln/1-9 writenl/1-9 debugprint/1-9 print/1 nl/0` (to the side channel,
//! never the query output).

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
    ("print", 1, |e, a, k| write(e, a, 1, k, Print::Plain)),
    ("nl", 0, |e, _, k| {
        e.output.push('\n');
        k(e)
    }),
];

/// ProbLog's printing builtins of one to nine arguments, written separated by spaces:
/// `write/N`, `writeln/N` and `writenl/N` (its name for writeln) unquoted, `debugprint/N`
/// quoted, on a line of its own (ProbLog sends it to stderr; tablog's side channel is there).
macro_rules! printing {
    ($($n:literal),*) => {
        pub const PRINTING: &[(&str, u32, Builtin)] = &[
            $(
                ("write", $n, |e, a, k| write(e, a, $n, k, Print::Plain)),
                ("writeln", $n, |e, a, k| write(e, a, $n, k, Print::Line)),
                ("writenl", $n, |e, a, k| write(e, a, $n, k, Print::Line)),
                ("debugprint", $n, |e, a, k| write(e, a, $n, k, Print::Debug)),
            )*
        ];
    };
}
printing!(1, 2, 3, 4, 5, 6, 7, 8, 9);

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

#[derive(Clone, Copy, PartialEq)]
enum Print {
    Plain,
    Line,
    Debug,
}

fn write(e: &mut Engine, args: TermRef, n: u32, k: Cont, how: Print) -> Res {
    for i in 0..n {
        if i > 0 {
            e.output.push(' ');
        }
        let d = e.heap.deref(args + i);
        let text = match e.heap.cell(d) {
            Cell::Atom(a) | Cell::Str(a) if how != Print::Debug => e.name(a).to_string(),
            _ => e.show(d),
        };
        e.output.push_str(&text);
    }
    if how != Print::Plain {
        e.output.push('\n');
    }
    k(e)
}
