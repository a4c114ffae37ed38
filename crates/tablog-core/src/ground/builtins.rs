//! The builtin registry: name/arity → Rust primitive. Control constructs (`,` `;` `->` `\+`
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

pub type Builtin = fn(&mut Engine, TermRef, Cont) -> Res;

pub mod arith;
pub mod collect;
pub mod compare;
pub mod control;
pub mod program;
pub mod terms;
pub mod text;

const FAMILIES: &[Table] = &[
    compare::TABLE,
    arith::TABLE,
    terms::TABLE,
    control::TABLE,
    text::TABLE,
    collect::TABLE,
    program::TABLE,
];

/// One family of builtins: (name, arity, primitive) rows.
pub type Table = &'static [(&'static str, u32, Builtin)];

/// What a front end adds to the standard builtins: a table of primitives and the bundled
/// libraries (name, Prolog source) that wrap them, e.g. the tabletop's `tt_*` and
/// `library(tabletop)`.
#[derive(Clone, Copy, Debug)]
pub struct Extension {
    pub builtins: Table,
    pub libraries: &'static [(&'static str, &'static str)],
}

/// The registry a session's programs resolve their calls and `use_module(library(_))`
/// directives against: the standard families, the bundled libraries, and any extensions.
/// A value, composed by the front end (`Builtins::standard().with(extension)`), so the core
/// never names what an extension brings.
#[derive(Clone, Debug)]
pub struct Builtins {
    tables: Vec<Table>,
    libraries: Vec<(&'static str, &'static str)>,
}

impl Default for Builtins {
    fn default() -> Self {
        Builtins::standard()
    }
}

impl Builtins {
    /// The builtins every program has, and the libraries of `stdlib/`.
    pub fn standard() -> Builtins {
        Builtins {
            tables: FAMILIES.to_vec(),
            libraries: crate::stdlib::LIBRARIES.to_vec(),
        }
    }

    /// These builtins plus an extension's (an extension never shadows a standard name).
    pub fn with(mut self, extension: Extension) -> Builtins {
        self.tables.push(extension.builtins);
        self.libraries.extend_from_slice(extension.libraries);
        self
    }

    /// Looks a builtin up by name and arity.
    pub fn lookup(&self, name: &str, arity: u32) -> Option<Builtin> {
        self.tables
            .iter()
            .flat_map(|t| t.iter())
            .find(|(n, a, _)| *n == name && *a == arity)
            .map(|(_, _, f)| *f)
    }

    /// True for builtins and control constructs (which programs may not redefine).
    pub fn is_builtin(&self, name: &str, arity: usize) -> bool {
        let arity = arity as u32;
        self.lookup(name, arity).is_some()
            || matches!(
                (name, arity),
                (",", 2)
                    | (";", 2)
                    | ("->", 2)
                    | ("*->", 2)
                    | ("\\+", 1)
                    | ("not", 1)
                    | ("true", 0)
                    | ("fail", 0)
                    | ("false", 0)
            )
            || (name == "call" && arity >= 1)
    }

    /// The source of a bundled library, by name.
    pub fn library(&self, name: &str) -> Option<&'static str> {
        self.libraries
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| *text)
    }

    /// The names of the bundled libraries, for help texts (`db` is a load directive).
    pub fn library_names(&self) -> String {
        let mut names: Vec<&str> = self.libraries.iter().map(|(n, _)| *n).collect();
        names.push("db");
        names.join(", ")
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
    let r = if e.heap.unify(a, b) { k(e) } else { Ok(()) };
    e.heap.undo(m);
    r
}

pub(crate) fn int_arg(e: &Engine, t: TermRef) -> Option<i64> {
    match e.heap.cell(e.heap.deref(t)) {
        Cell::Int(i) => Some(i),
        _ => None,
    }
}
