//! Arithmetic builtins: `is/2`, the comparisons, `between/3`, `succ/2`, `plus/3`.

use super::{int_arg, mode_error, unify_then, Builtin};
use crate::ground::engine::arith::{self, Num};
use crate::ground::engine::{Cont, Engine, Res};
use crate::ground::heap::TermRef;
use crate::ir::term::Cell;
use std::cmp::Ordering;

pub const TABLE: &[(&str, u32, Builtin)] = &[
    ("is", 2, is),
    ("<", 2, |e, a, k| {
        num_cmp(e, a, k, "<", |o| o == Ordering::Less)
    }),
    (">", 2, |e, a, k| {
        num_cmp(e, a, k, ">", |o| o == Ordering::Greater)
    }),
    ("=<", 2, |e, a, k| {
        num_cmp(e, a, k, "=<", |o| o != Ordering::Greater)
    }),
    (">=", 2, |e, a, k| {
        num_cmp(e, a, k, ">=", |o| o != Ordering::Less)
    }),
    ("=:=", 2, |e, a, k| {
        num_cmp(e, a, k, "=:=", |o| o == Ordering::Equal)
    }),
    ("=\\=", 2, |e, a, k| {
        num_cmp(e, a, k, "=\\=", |o| o != Ordering::Equal)
    }),
    ("between", 3, between),
    ("succ", 2, succ),
    ("plus", 3, plus),
];

fn is(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let v = match arith::eval_operand(e, args + 1, "is")? {
        Num::Float(x) => Num::Float(crate::ir::pretty::problog_round(x)),
        n => n,
    };
    let t = e.heap.push(v.cell());
    unify_then(e, args, t, k)
}

fn num_cmp(e: &mut Engine, args: TermRef, k: Cont, op: &str, test: fn(Ordering) -> bool) -> Res {
    let x = arith::eval_operand(e, args, op)?;
    let y = arith::eval_operand(e, args + 1, op)?;
    if test(arith::compare(x, y)) {
        k(e)
    } else {
        Ok(())
    }
}

fn between(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let lo =
        int_arg(e, args).ok_or_else(|| mode_error(e, "between/3 needs an integer lower bound"))?;
    let hi = match e.heap.cell(e.heap.deref(args + 1)) {
        Cell::Int(i) => i,
        Cell::Atom(a) if matches!(e.name(a), "inf" | "infinite") => i64::MAX,
        _ => return Err(mode_error(e, "between/3 needs an integer upper bound")),
    };
    if let Some(x) = int_arg(e, args + 2) {
        return if lo <= x && x <= hi { k(e) } else { Ok(()) };
    }
    if !e.heap.is_var(args + 2) {
        return Err(mode_error(
            e,
            "between/3: third argument must be an integer or unbound",
        ));
    }
    let mut i = lo;
    while i <= hi {
        e.charge(1)?;
        let t = e.heap.push(Cell::Int(i));
        unify_then(e, args + 2, t, k)?;
        e.heap.cells.pop();
        if i == i64::MAX {
            break;
        }
        i += 1;
    }
    Ok(())
}

fn succ(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    match (int_arg(e, args), int_arg(e, args + 1)) {
        (Some(a), _) if a >= 0 => {
            let t = e.heap.push(Cell::Int(a + 1));
            unify_then(e, args + 1, t, k)
        }
        (None, Some(b)) if b > 0 => {
            let t = e.heap.push(Cell::Int(b - 1));
            unify_then(e, args, t, k)
        }
        (None, Some(0)) => Ok(()),
        _ => Err(mode_error(e, "succ/2 needs a non-negative integer")),
    }
}

fn plus(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let (a, b, c) = (int_arg(e, args), int_arg(e, args + 1), int_arg(e, args + 2));
    let (slot, v) = match (a, b, c) {
        (Some(a), Some(b), _) => (args + 2, a + b),
        (Some(a), None, Some(c)) => (args + 1, c - a),
        (None, Some(b), Some(c)) => (args, c - b),
        _ => return Err(mode_error(e, "plus/3 needs two integer arguments")),
    };
    let t = e.heap.push(Cell::Int(v));
    unify_then(e, slot, t, k)
}
