//! The bundled Prolog libraries (`stdlib/*.pl`), embedded at build time and loaded by
//! `:- use_module(library(NAME)).`

/// Source text of a bundled library, by its canonical name.
pub fn library(name: &str) -> Option<&'static str> {
    Some(match name {
        "lists" => include_str!("../stdlib/lists.pl"),
        "apply" => include_str!("../stdlib/apply.pl"),
        "aggregate" => include_str!("../stdlib/aggregate.pl"),
        "cut" => include_str!("../stdlib/cut.pl"),
        "scope" => include_str!("../stdlib/scope.pl"),
        "string" => include_str!("../stdlib/string.pl"),
        "collect" => include_str!("../stdlib/collect.pl"),
        "tabletop" => include_str!("../stdlib/tabletop.pl"),
        _ => return None,
    })
}

/// The canonical name of a bundled library (`apply_macros` and friends are not bundled).
pub fn canonical(name: &str) -> Option<&'static str> {
    ["lists", "apply", "aggregate", "cut", "scope", "string", "collect", "tabletop"].into_iter().find(|&l| l == name)
}

/// Libraries whose predicates are built in already, so loading them is a no-op.
pub fn is_builtin_library(name: &str) -> bool {
    matches!(name, "problog" | "assoc" | "between" | "control" | "builtin" | "assert")
}

/// Names of the bundled libraries, for help texts.
pub const BUNDLED: &str = "lists, apply, aggregate, collect, cut, scope, string, tabletop, db";
