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
    let rows = rows(text);
    let mut data = rows.iter().skip(1).filter(|(_, r)| !r.is_empty());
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
    for (line, row) in rows.iter().skip(1).filter(|(_, r)| !r.is_empty()) {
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

/// The rows of a CSV text as Python's `csv.reader` reads them (comma-separated, `"` quotes
/// with `""` inside, quoted cells may span lines; an empty line is an empty row), each with
/// its 1-based line number.
fn rows(text: &str) -> Vec<(usize, Vec<String>)> {
    let mut out = Vec::new();
    let mut chars = text.chars().peekable();
    let mut line = 1;
    while chars.peek().is_some() {
        let start = line;
        let mut row = Vec::new();
        let mut cell = String::new();
        let mut at_start = true;
        let mut quoted = false;
        let mut any = false;
        while let Some(c) = chars.next() {
            match c {
                '"' if quoted && chars.peek() == Some(&'"') => {
                    chars.next();
                    cell.push('"');
                }
                '"' if quoted => quoted = false,
                '"' if at_start => {
                    quoted = true;
                    at_start = false;
                    any = true;
                }
                '\n' | '\r' if !quoted => {
                    if c == '\r' && chars.peek() == Some(&'\n') {
                        chars.next();
                    }
                    line += 1;
                    break;
                }
                ',' if !quoted => {
                    row.push(std::mem::take(&mut cell));
                    at_start = true;
                    any = true;
                }
                c => {
                    if c == '\n' {
                        line += 1;
                    }
                    cell.push(c);
                    at_start = false;
                    any = true;
                }
            }
        }
        if any {
            row.push(cell);
        }
        out.push((start, row));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::rows;

    #[test]
    fn rows_read_like_python_csv() {
        let r = rows("a,b\n\"x, y\",\"say \"\"hi\"\"\"\n\n1,\n");
        assert_eq!(r[0].1, vec!["a", "b"]);
        assert_eq!(r[1].1, vec!["x, y", "say \"hi\""]);
        assert!(r[2].1.is_empty());
        assert_eq!(r[3], (4, vec!["1".to_string(), String::new()]));
    }
}
