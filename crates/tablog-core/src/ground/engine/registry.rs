//! The builtin registry the engine resolves calls through: name/arity → primitive, plus the
//! bundled libraries. A value the session composes ([`Builtins::standard`], defined with the
//! standard families in `ground::builtins`, then `.with(extension)`), so the engine never
//! names a builtin family and an extension (the tabletop) registers its own.

use super::{Cont, Engine, Res};
use crate::ground::heap::TermRef;

/// A Rust primitive: the engine, the call's argument cells, the continuation per solution.
pub type Builtin = fn(&mut Engine, TermRef, Cont) -> Res;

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
    /// No builtins and no libraries (the start of [`Builtins::standard`]).
    pub(crate) fn empty() -> Builtins {
        Builtins {
            tables: Vec::new(),
            libraries: Vec::new(),
        }
    }

    /// These builtins plus an extension's (an extension never shadows a standard name).
    pub fn with(mut self, extension: Extension) -> Builtins {
        self.tables.push(extension.builtins);
        self.libraries.extend_from_slice(extension.libraries);
        self
    }

    /// The names of the builtins a program may call (for completion; internal `$` names
    /// left out), in table order, with repeats.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.tables
            .iter()
            .flat_map(|t| t.iter())
            .map(|(n, _, _)| *n)
            .filter(|n| !n.starts_with('$'))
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
