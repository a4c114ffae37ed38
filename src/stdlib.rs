//! The bundled Prolog libraries (`stdlib/*.pl`), embedded at build time and loaded by
//! `:- use_module(library(NAME)).`

/// Source text of a bundled library.
pub fn library(name: &str) -> Option<&'static str> {
    match name {
        "lists" | "apply" => Some(include_str!("../stdlib/lists.pl")),
        "tabletop" => Some(include_str!("../stdlib/tabletop.pl")),
        _ => None,
    }
}

/// Libraries whose predicates are built in already, so loading them is a no-op.
pub fn is_builtin_library(name: &str) -> bool {
    matches!(name, "problog" | "aggregate" | "assoc" | "string" | "between")
}
