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

/// The standard library that defines `name/arity` (`member/2` → `lists`), for the help of an
/// unknown-predicate error: the program may only have forgotten its `use_module`.
pub fn library_defining(name: &str, arity: usize) -> Option<&'static str> {
    library_heads()
        .iter()
        .find(|(_, n, a)| n == name && *a == arity)
        .map(|&(library, ..)| library)
}

/// Every public predicate of the standard libraries: `(library, name, arity)`.
pub fn library_heads() -> &'static [(&'static str, String, usize)] {
    static HEADS: std::sync::OnceLock<Vec<(&'static str, String, usize)>> =
        std::sync::OnceLock::new();
    HEADS.get_or_init(|| {
        let mut heads = Vec::new();
        for &(library, text) in LIBRARIES {
            let (parsed, _) = crate::syntax::parse(crate::source::FileId(u32::MAX), text);
            for item in parsed.items {
                if let crate::syntax::ast::Item::Clause {
                    head: crate::syntax::ast::Head::Plain(head),
                    ..
                } = item
                {
                    if let Some((n, args)) = head.callable() {
                        if !n.starts_with('$') {
                            heads.push((library, n.to_string(), args.len()));
                        }
                    }
                }
            }
        }
        heads
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn finds_the_library_of_a_predicate() {
        assert_eq!(super::library_defining("member", 2), Some("lists"));
        assert_eq!(super::library_defining("maplist", 3), Some("apply"));
        assert_eq!(super::library_defining("member", 7), None);
        assert_eq!(super::library_defining("no_such_thing", 1), None);
    }
}
