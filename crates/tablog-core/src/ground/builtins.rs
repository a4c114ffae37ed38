//! The standard builtins: name/arity → Rust primitive, in the registry value
//! [`Builtins::standard`] (the registry type itself is the engine's). Control constructs (`,` `;` `->` `\+`
//! `call/N`) live in the engine; everything else a program can call without defining it is
//! here, one file per family. Library-only primitives are `$`-prefixed and wrapped by
//! `stdlib/*.pl`, so a program that does not load the library may define the public name.
//!
//! Builtins add no literals of their own, except the collecting ones (`findall/3`, `all/3`),
//! whose result lists are conditioned on which solutions hold.

use crate::diagnostics::ErrorClass;
use crate::ground::engine::{Cont, Engine, Halt, Res};
use crate::ground::heap::TermRef;
use crate::ir::term::Cell;

pub use crate::ground::engine::registry::{Builtin, Builtins, Extension, Table};

pub mod arith;
pub mod collect;
pub mod compare;
pub mod control;
pub mod db;
pub mod program;
pub mod terms;
pub mod text;

const FAMILIES: &[Table] = &[
    compare::TABLE,
    arith::TABLE,
    terms::TABLE,
    control::TABLE,
    control::PRINTING,
    text::TABLE,
    collect::TABLE,
    program::TABLE,
    db::TABLE,
];

impl Builtins {
    /// The builtins every program has, and the libraries of `stdlib/`.
    pub fn standard() -> Builtins {
        let mut builtins = Builtins::empty();
        for &table in FAMILIES {
            builtins = builtins.with(Extension {
                builtins: table,
                libraries: &[],
            });
        }
        builtins.with(Extension {
            builtins: &[],
            libraries: crate::stdlib::LIBRARIES,
        })
    }
}

/// A `CallModeError` for arguments of the wrong mode or type.
pub(crate) fn mode_error(e: &Engine, what: &str) -> Halt {
    e.error(
        ErrorClass::CallModeError,
        "tablog::builtin::mode",
        format!("invalid arguments: {what}"),
    )
}

/// Unifies `a` and `b`, runs `k` on success, and undoes the bindings.
pub(crate) fn unify_then(e: &mut Engine, a: TermRef, b: TermRef, k: Cont) -> Res {
    let m = e.heap.mark();
    let r = if e.heap.unify(a, b) {
        k(e)
    } else {
        e.occurs_check()
    };
    e.heap.undo(m);
    r
}

pub(crate) fn int_arg(e: &Engine, t: TermRef) -> Option<i64> {
    match e.heap.cell(e.heap.deref(t)) {
        Cell::Int(i) => Some(i),
        _ => None,
    }
}
