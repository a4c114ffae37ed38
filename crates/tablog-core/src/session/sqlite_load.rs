//! `:- sqlite_load(File).` and `:- sqlite_load(File, Table).` (ProbLog's library(db)): an open
//! [`Database`] → one clause per table, `T(C1, .., Cn) :- '$db_rows'(Db, 'T', T(C1, .., Cn)).`,
//! so the rows stay in the database and each call looks up only those that match its bound
//! arguments (see `ground::builtins::db`).

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::loader::Database;
use crate::source::Span;

/// The clauses that make `db`'s tables (all, or the one named `only`) predicates; `index` is
/// the database's place in `Program::databases`.
pub(super) fn clauses(
    db: &dyn Database,
    index: usize,
    only: Option<&str>,
    span: Span,
) -> Result<String, Box<Diagnostic>> {
    let tables = db.tables();
    if let Some(name) = only {
        if !tables.iter().any(|t| t.name == name) {
            let names: Vec<&str> = tables.iter().map(|t| t.name.as_str()).collect();
            return Err(Box::new(
                Diagnostic::new(
                    ErrorClass::UserError,
                    "tablog::db::table",
                    format!("the database has no table `{name}`"),
                )
                .at(span, "loaded here")
                .help(format!("its tables: {}", names.join(", "))),
            ));
        }
    }
    let mut text = String::new();
    for table in tables.iter().filter(|t| only.is_none_or(|n| t.name == n)) {
        let name = quoted(&table.name);
        let vars: Vec<String> = (0..table.columns.len()).map(|i| format!("C{i}")).collect();
        let head = if vars.is_empty() {
            name.clone()
        } else {
            format!("{name}({})", vars.join(", "))
        };
        text.push_str(&format!("{head} :- '$db_rows'({index}, {name}, {head}).\n"));
    }
    Ok(text)
}

/// A table name as a quoted atom (any SQL name is then a valid predicate name).
fn quoted(name: &str) -> String {
    format!("'{}'", name.replace('\\', "\\\\").replace('\'', "\\'"))
}
