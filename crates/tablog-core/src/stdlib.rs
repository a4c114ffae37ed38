//! The bundled Prolog libraries (`stdlib/*.pl`), embedded at build time and loaded by
//! `:- use_module(library(NAME)).` through the session's [`crate::ground::builtins::Builtins`]
//! (extensions add their own libraries there).

/// Name and source text of every standard library.
pub const LIBRARIES: &[(&str, &str)] = &[
    ("lists", include_str!("../stdlib/lists.pl")),
    ("apply", include_str!("../stdlib/apply.pl")),
    ("aggregate", include_str!("../stdlib/aggregate.pl")),
    ("collect", include_str!("../stdlib/collect.pl")),
    ("cut", include_str!("../stdlib/cut.pl")),
    ("scope", include_str!("../stdlib/scope.pl")),
    ("string", include_str!("../stdlib/string.pl")),
];

/// Libraries whose predicates are built in already, so loading them is a no-op.
pub fn is_builtin_library(name: &str) -> bool {
    matches!(
        name,
        "problog" | "assoc" | "between" | "control" | "builtin" | "assert"
    )
}
