//! `:- csv_load(File, Pred).` (ProbLog's `library(db)`): a CSV table with a header row →
//! one clause of `Pred/Columns` per data row.
//!
//! As in ProbLog, each column's type comes from the first data row (an integer, else a float,
//! else text) and later rows must fit it (`InvalidValue` otherwise). A text cell (trimmed) is
//! the atom ProbLog makes of it, whose name carries its quotes: `'ann'` is not the atom `ann`
//! of the program text, but ProbLog's SQL lookup finds it for a call with `ann`, so the session
//! registers it as a quoted alias of `ann` (`Program::quoted_aliases`, honoured by
//! unification) and switches off first-argument indexing for the table's clauses. A text that
//! needs quotes anyway (`'den haag'`) is the ordinary atom, which prints the same.

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::source::Span;
use crate::syntax::ast::{Head, Item, Term, TermKind};

#[derive(Clone, Copy, PartialEq)]
enum Column {
    Int,
    Float,
    Text,
}

/// The clauses of `pred` for the table `text` (`None`: the file was not found, `shown` names
/// it); errors point at the directive (`span`).
pub fn clauses(
    text: Option<&str>,
    shown: &str,
    pred: &str,
    span: Span,
) -> Result<Vec<Item>, Box<Diagnostic>> {
    let text = text.ok_or_else(|| {
        Box::new(
            Diagnostic::new(
                ErrorClass::UserError,
                "tablog::db::missing",
                format!("Can't find csv file '{shown}'"),
            )
            .at(span, "loaded here"),
        )
    })?;
    let rows = rows(text).map_err(|e| {
        Box::new(
            Diagnostic::new(
                ErrorClass::InvalidValue,
                "tablog::db::csv",
                format!("csv file '{shown}' cannot be read: {e}"),
            )
            .at(span, "loaded here"),
        )
    })?;
    let mut data = rows.iter().skip(1);
    let Some((_, first)) = data.next() else {
        return Err(Box::new(
            Diagnostic::new(
                ErrorClass::InvalidValue,
                "tablog::db::empty",
                format!("csv file '{shown}' has no data row"),
            )
            .at(span, "loaded here")
            .help("the first row names the columns, the rows after it are the facts"),
        ));
    };
    let width = rows[0].1.len();
    let columns: Vec<Column> = first
        .iter()
        .take(width)
        .map(|cell| column_of(cell))
        .collect();
    let mut items = Vec::new();
    for (line, row) in rows.iter().skip(1) {
        if row.len() < width {
            return Err(Box::new(
                Diagnostic::new(
                    ErrorClass::InvalidValue,
                    "tablog::db::width",
                    format!(
                        "{shown}:{line}. Expected {width} values, found {}",
                        row.len()
                    ),
                )
                .at(span, "loaded here"),
            ));
        }
        let mut args = Vec::with_capacity(width);
        for (cell, column) in row.iter().zip(&columns) {
            let value = cell_term(cell, *column, span).ok_or_else(|| {
                let ty = if *column == Column::Int {
                    "int"
                } else {
                    "float"
                };
                Box::new(
                    Diagnostic::new(
                        ErrorClass::InvalidValue,
                        "tablog::db::value",
                        format!("{shown}:{line}. Expected type {ty}, found value {cell}"),
                    )
                    .at(span, "loaded here")
                    .help("a column's type is that of its first data row"),
                )
            })?;
            args.push(value);
        }
        let head = if args.is_empty() {
            Term::atom(span, pred)
        } else {
            Term {
                span,
                kind: TermKind::Compound(pred.into(), args),
            }
        };
        items.push(Item::Clause {
            head: Head::Plain(head),
            body: None,
            span,
        });
    }
    Ok(items)
}

/// The column type a first-row cell gives (Python's `int()`, then `float()`).
fn column_of(cell: &str) -> Column {
    let t = cell.trim();
    if t.parse::<i64>().is_ok() {
        Column::Int
    } else if t.parse::<f64>().is_ok() {
        Column::Float
    } else {
        Column::Text
    }
}

fn cell_term(cell: &str, column: Column, span: Span) -> Option<Term> {
    let t = cell.trim();
    let kind = match column {
        Column::Int => TermKind::Int(t.parse().ok()?),
        Column::Float => TermKind::Float(t.parse().ok()?),
        Column::Text => {
            let mut printed = String::new();
            crate::ir::pretty::write_atom(&mut printed, t);
            TermKind::Atom(if printed == t {
                format!("'{t}'")
            } else {
                t.to_string()
            })
        }
    };
    Some(Term { span, kind })
}

/// The rows of a CSV text (RFC 4180, as Python's `csv.reader` reads them: comma-separated, `"`
/// quotes with `""` inside, quoted cells may span lines; empty lines are no rows), each with
/// the 1-based line it starts on.
fn rows(text: &str) -> Result<Vec<(usize, Vec<String>)>, csv::Error> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut out = Vec::new();
    let mut record = csv::StringRecord::new();
    // The byte offset and line where the previous row ended.
    let (mut end, mut line) = (0, 1);
    while reader.read_record(&mut record)? {
        // The reader's position is past the previous row, before the line breaks it skipped.
        let start = text.len() - text[end..].trim_start_matches(['\r', '\n']).len();
        line += text[end..start].matches('\n').count();
        out.push((line, record.iter().map(str::to_string).collect()));
        end = reader.position().byte() as usize;
        line += text[start..end].matches('\n').count();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::{clauses, rows};
    use crate::syntax::ast::{Head, TermKind};

    #[test]
    fn rows_read_like_python_csv() {
        let r = rows("a,b\n\"x, y\",\"say \"\"hi\"\"\"\n\n1,\n").expect("reads");
        assert_eq!(r[0].1, vec!["a", "b"]);
        assert_eq!(r[1].1, vec!["x, y", "say \"hi\""]);
        assert_eq!(r[2], (4, vec!["1".to_string(), String::new()]));
        assert_eq!(r.len(), 3, "the empty line is no row");
    }

    /// A quoted cell may hold a comma and a line break; the rows after it keep their line
    /// numbers (also with CRLF line ends).
    #[test]
    fn quoted_newline_and_comma() {
        for eol in ["\n", "\r\n"] {
            let text = [
                "name,note",
                "ann,\"two",
                "lines, one cell\"",
                "bob,plain",
                "",
            ]
            .join(eol);
            let r = rows(&text).expect("reads");
            let note = format!("two{eol}lines, one cell");
            assert_eq!(r[1], (2, vec!["ann".to_string(), note]), "{eol:?}");
            assert_eq!(
                r[2],
                (4, vec!["bob".to_string(), "plain".to_string()]),
                "{eol:?}"
            );
            assert_eq!(r.len(), 3);
        }
    }

    /// Through `clauses`: the quoted cell is one atom, and a later error names its line.
    #[test]
    fn clauses_of_a_quoted_multiline_cell() {
        let span = crate::source::Span::default();
        let items = clauses(Some("name,n\n\"a,\nb\",1\nc,2\n"), "t.csv", "p", span).expect("loads");
        assert_eq!(items.len(), 2);
        let crate::syntax::ast::Item::Clause {
            head: Head::Plain(head),
            ..
        } = &items[0]
        else {
            panic!("a fact");
        };
        let Some(("p", [name, _])) = head.callable() else {
            panic!("p/2: {head:?}");
        };
        assert_eq!(name.kind, TermKind::Atom("a,\nb".into()));
        let err = clauses(Some("name,n\n\"a,\nb\",1\nc,x\n"), "t.csv", "p", span)
            .expect_err("x is no int");
        assert_eq!(err.message, "t.csv:4. Expected type int, found value x");
    }
}
