//! Training examples: ProbLog `.ev` files or CSV tables → interpretations (lists of observed
//! ground atoms with their truth values).
//!
//! - `.ev`: `evidence(Atom, true|false).`, `evidence(Atom).`, `evidence(\+Atom).` and
//!   `observe(Atom).` facts; a line starting with `---` ends one interpretation.
//! - CSV: a header of ground atoms (quote those that contain commas), then one row per
//!   interpretation with `1`/`true`, `0`/`false`, or an empty cell (not observed).
//!
//! Atoms are kept as text in one canonical spelling (no layout), so equal atoms compare equal.

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::session::Session;
use crate::source::{SourceMap, Span};
use crate::syntax::{self, ast};
use std::ops::Range;

/// One interpretation: observed atoms (canonical text) and their values, in file order.
/// Two examples are equal when they observe the same atoms alike, wherever they were read.
#[derive(Clone, Debug)]
pub struct Example {
    pub atoms: Vec<(String, bool)>,
    /// Where each atom was observed (beside `atoms`; empty for examples built in code), so an
    /// error about an atom points at its line of the example file.
    pub spans: Vec<Span>,
}

impl Example {
    /// An example built in code, read from no file.
    pub fn new(atoms: Vec<(String, bool)>) -> Example {
        Example {
            atoms,
            spans: Vec::new(),
        }
    }
}

impl PartialEq for Example {
    fn eq(&self, other: &Example) -> bool {
        self.atoms == other.atoms
    }
}

impl Eq for Example {}

impl std::hash::Hash for Example {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        self.atoms.hash(h);
    }
}

/// Reads examples from a file through the session's loader; `.csv` files are tables,
/// anything else `.ev`. The file becomes one of the session's sources.
pub fn read(
    session: &mut Session,
    path: &std::path::Path,
) -> Result<Vec<Example>, Vec<Diagnostic>> {
    let text = session.read_file(path, "tablog::lfi::read")?;
    let name = path.display().to_string();
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
    {
        parse_csv(&name, &text, &mut session.sources)
    } else {
        parse_ev(&name, &text, &mut session.sources)
    }
}

/// Parses `.ev` text: interpretations separated by `---` lines.
pub fn parse_ev(
    name: &str,
    text: &str,
    sources: &mut SourceMap,
) -> Result<Vec<Example>, Vec<Diagnostic>> {
    let file = sources.add(name, text);
    let mut examples = Vec::new();
    let mut errors = Vec::new();
    let mut chunk_start = 0;
    let mut offset = 0;
    let mut chunks = Vec::new();
    for line in text.split_inclusive('\n') {
        if line.trim_start().starts_with("---") {
            chunks.push((chunk_start, offset));
            chunk_start = offset + line.len();
        }
        offset += line.len();
    }
    chunks.push((chunk_start, text.len()));
    for (start, end) in chunks {
        // Each chunk is parsed on its own; spans are moved back to file offsets on errors.
        let (program, errs) = syntax::parse(file, &text[start..end]);
        errors.extend(errs.into_iter().map(|d| shifted(d, start)));
        let (mut atoms, mut spans) = (Vec::new(), Vec::new());
        for item in &program.items {
            match evidence_of(item) {
                Ok(Some(pair)) => {
                    atoms.push(pair);
                    let at = item_span(item);
                    spans.push(Span {
                        file,
                        start: at.start + start as u32,
                        end: at.end + start as u32,
                    });
                }
                Ok(None) => {}
                Err(d) => errors.push(shifted(*d, start)),
            }
        }
        if !atoms.is_empty() {
            examples.push(Example { atoms, spans });
        }
    }
    if errors.is_empty() {
        Ok(examples)
    } else {
        Err(errors)
    }
}

/// Moves a diagnostic's spans by `offset` bytes.
fn shifted(mut d: Diagnostic, offset: usize) -> Diagnostic {
    let shift = |s: &mut Span| {
        s.start += offset as u32;
        s.end += offset as u32;
    };
    if let Some(s) = d.span.as_mut() {
        shift(s);
    }
    d.related.iter_mut().for_each(|(s, _)| shift(s));
    d
}

/// The span of a clause or directive.
fn item_span(item: &ast::Item) -> Span {
    match item {
        ast::Item::Clause { span, .. } | ast::Item::Directive { span, .. } => *span,
    }
}

/// `evidence(A, V)`, `evidence(A)`, `evidence(\+A)`, `observe(A)`; other clauses are ignored.
fn evidence_of(item: &ast::Item) -> Result<Option<(String, bool)>, Box<Diagnostic>> {
    let ast::Item::Clause {
        head: ast::Head::Plain(head),
        body: None,
        span,
    } = item
    else {
        return Ok(None);
    };
    let (atom, value) = match head.callable() {
        Some(("evidence", [a, v])) => {
            let value = match v.callable() {
                Some(("true", [])) => true,
                Some(("false" | "fail", [])) => false,
                _ => {
                    return Err(Box::new(
                        Diagnostic::new(
                            ErrorClass::InvalidValue,
                            "tablog::lfi::evidence_value",
                            "evidence value is not `true` or `false`",
                        )
                        .at(v.span, "here"),
                    ))
                }
            };
            (a, value)
        }
        Some(("evidence" | "observe", [a])) => match a.callable() {
            Some(("\\+", [inner])) => (inner, false),
            _ => (a, true),
        },
        _ => return Ok(None),
    };
    if !matches!(
        atom.kind,
        ast::TermKind::Atom(_) | ast::TermKind::Compound(..)
    ) {
        return Err(Box::new(
            Diagnostic::new(
                ErrorClass::InvalidValue,
                "tablog::lfi::evidence_atom",
                "evidence must be on an atom",
            )
            .at(atom.span, "not an atom"),
        ));
    }
    if has_var(atom) {
        return Err(Box::new(
            Diagnostic::new(
                ErrorClass::NonGroundQuery,
                "tablog::lfi::non_ground_evidence",
                "evidence in an example must be ground",
            )
            .at(*span, "has a variable"),
        ));
    }
    Ok(Some((canonical(atom), value)))
}

fn has_var(t: &ast::Term) -> bool {
    match &t.kind {
        ast::TermKind::Var(_) => true,
        ast::TermKind::Compound(_, args) => args.iter().any(has_var),
        _ => false,
    }
}

/// The canonical text of a term: its tokens without layout, as ProbLog prints ground atoms.
pub fn canonical(t: &ast::Term) -> String {
    let mut out = String::new();
    write_term(&mut out, t);
    out
}

fn write_term(out: &mut String, t: &ast::Term) {
    match &t.kind {
        ast::TermKind::Atom(a) => crate::ir::pretty::write_atom(out, a),
        ast::TermKind::Var(v) => out.push_str(v),
        ast::TermKind::Int(i) => out.push_str(&i.to_string()),
        ast::TermKind::Float(x) => out.push_str(&crate::ir::pretty::format_float(*x)),
        ast::TermKind::Str(s) => {
            out.push('"');
            out.push_str(s);
            out.push('"');
        }
        ast::TermKind::Compound(f, args) => {
            crate::ir::pretty::write_atom(out, f);
            out.push('(');
            for (i, a) in args.iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                write_term(out, a);
            }
            out.push(')');
        }
    }
}

/// Names of a CSV table's first header cell when that column numbers or names the examples
/// instead of naming an atom.
pub const ID_COLUMNS: &[&str] = &["trial", "example", "id"];

/// Parses a CSV table: a header of atoms (and perhaps an [`ID_COLUMNS`] column), one row per
/// interpretation.
pub fn parse_csv(
    name: &str,
    text: &str,
    sources: &mut SourceMap,
) -> Result<Vec<Example>, Vec<Diagnostic>> {
    let file = sources.add(name, text);
    let span = |range: &Range<usize>| Span {
        file,
        start: range.start as u32,
        end: range.end as u32,
    };
    let rows = csv_rows(text).map_err(|e| {
        vec![Diagnostic::new(
            ErrorClass::ParseError,
            "tablog::lfi::csv",
            format!("{name} is not a CSV table: {e}"),
        )]
    })?;
    let mut rows = rows.into_iter();
    let Some(header) = rows.next() else {
        return Ok(Vec::new());
    };
    let mut atoms = Vec::with_capacity(header.len());
    let mut errors = Vec::new();
    for (k, (range, cell)) in header.iter().enumerate() {
        let at = span(range);
        // A first column that numbers or names the examples (`tablog explore` writes `trial`).
        if k == 0 && ID_COLUMNS.contains(&cell.trim()) {
            atoms.push(None);
            continue;
        }
        match syntax::parse_term(file, cell.trim()) {
            Ok(t) if matches!(t.kind, ast::TermKind::Atom(_) | ast::TermKind::Compound(..)) && !has_var(&t) => atoms.push(Some(canonical(&t))),
            _ => errors.push(
                Diagnostic::new(ErrorClass::ParseError, "tablog::lfi::csv_header", format!("the column `{}` is not a ground atom", cell.trim()))
                    .at(at, "in the header")
                    .help("each header cell names a ground atom, e.g. `disp_mag(o1,2)` (quote cells that contain commas)"),
            ),
        }
    }
    let mut examples = Vec::new();
    for row in rows {
        if row.iter().all(|(_, c)| c.trim().is_empty()) {
            continue;
        }
        let (mut observed, mut spans) = (Vec::new(), Vec::new());
        for (k, (range, cell)) in row.iter().enumerate() {
            if matches!(atoms.get(k), Some(None)) {
                continue;
            }
            let value = match cell.trim() {
                "" => continue,
                "1" | "true" | "t" | "yes" => true,
                "0" | "false" | "f" | "no" => false,
                other => {
                    let at = span(range);
                    errors.push(
                        Diagnostic::new(ErrorClass::InvalidValue, "tablog::lfi::csv_value", format!("`{other}` is not a truth value"))
                            .at(at, "here")
                            .help("write 1 or 0 (true or false), or leave the cell empty when the atom was not observed"),
                    );
                    continue;
                }
            };
            match atoms.get(k) {
                Some(Some(a)) => {
                    observed.push((a.clone(), value));
                    spans.push(span(range));
                }
                _ => {
                    let at = span(range);
                    errors.push(
                        Diagnostic::new(
                            ErrorClass::ParseError,
                            "tablog::lfi::csv_width",
                            "this row has more cells than the header",
                        )
                        .at(at, "extra cell"),
                    );
                }
            }
        }
        if !observed.is_empty() {
            examples.push(Example {
                atoms: observed,
                spans,
            });
        }
    }
    if errors.is_empty() {
        Ok(examples)
    } else {
        Err(errors)
    }
}

/// A CSV row: each cell's byte range in the text and its value.
type Row = Vec<(Range<usize>, String)>;

/// The rows of a CSV text (RFC 4180: comma-separated, `"` quotes with `""` inside, a quoted cell
/// may hold commas and line breaks; empty lines are no rows), each cell with the byte range of
/// its text in `text`, quotes included.
fn csv_rows(text: &str) -> Result<Vec<Row>, csv::Error> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(text.as_bytes());
    let bytes = text.as_bytes();
    let mut rows = Vec::new();
    let mut record = csv::StringRecord::new();
    let mut end = 0;
    while reader.read_record(&mut record)? {
        // The reader's position is past the previous row, before the line breaks it skipped.
        let mut at = text.len() - text[end..].trim_start_matches(['\r', '\n']).len();
        end = reader.position().byte() as usize;
        let row_end = at + text[at..end].trim_end_matches(['\r', '\n']).len();
        let mut exact = true;
        let mut cells = Vec::with_capacity(record.len());
        for cell in &record {
            // A quoted cell's text is its value, with `""` for each `"`, between quotes.
            let width = match bytes.get(at) {
                Some(b'"') => cell.len() + cell.matches('"').count() + 2,
                _ => cell.len(),
            };
            let cell_end = at + width;
            // Only text after a closing quote that holds a quote again (`"a"b"`) has another
            // width: from there on, each cell is shown as the rest of the row.
            exact =
                exact && (cell_end == row_end || (cell_end < row_end && bytes[cell_end] == b','));
            if !exact {
                cells.push((at..row_end, cell.to_string()));
                continue;
            }
            cells.push((at..cell_end, cell.to_string()));
            at = (cell_end + 1).min(row_end);
        }
        rows.push(cells);
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::{parse_csv, parse_ev, Example};
    use crate::diagnostics::Diagnostic;
    use crate::source::SourceMap;

    #[test]
    fn ev_interpretations() {
        let text = "evidence(a, true).\nevidence( b(1, x) ,false).\n---\nevidence(\\+c).\nobserve(d).\n---\n% empty\n";
        let ex = parse_ev("t.ev", text, &mut SourceMap::default()).expect("parses");
        assert_eq!(
            ex,
            vec![
                Example::new(vec![("a".into(), true), ("b(1,x)".into(), false)]),
                Example::new(vec![("c".into(), false), ("d".into(), true)]),
            ]
        );
    }

    #[test]
    fn csv_table() {
        let text = "a,\"b(1,x)\",c\n1,0,\n,,true\n";
        let ex = parse_csv("t.csv", text, &mut SourceMap::default()).expect("parses");
        assert_eq!(
            ex,
            vec![
                Example::new(vec![("a".into(), true), ("b(1,x)".into(), false)]),
                Example::new(vec![("c".into(), true)])
            ]
        );
        let bad = parse_csv("t.csv", "a,b\n1,2\n", &mut SourceMap::default())
            .expect_err("2 is not a truth value");
        assert!(bad[0].message.contains("`2`"));
    }

    /// Quoted cells may hold commas and line breaks (RFC 4180, as `csv_load/2` reads them);
    /// errors after them still point at their cell.
    #[test]
    fn csv_quoted_comma_and_newline() {
        let text = "a,\"b(1,\r\n  x)\",\"c\"\r\n\"1\",\"0\n\",\r\n\r\n,,\"true\"\r\n";
        let ex = parse_csv("t.csv", text, &mut SourceMap::default()).expect("parses");
        assert_eq!(
            ex,
            vec![
                Example::new(vec![("a".into(), true), ("b(1,x)".into(), false)]),
                Example::new(vec![("c".into(), true)])
            ]
        );
        let text = "\"p(\"\"a,b\"\")\",\"q(1,\n2)\"\n1,maybe,\"1\"\n";
        let bad = parse_csv("t.csv", text, &mut SourceMap::default()).expect_err("bad cells");
        assert_eq!(bad.len(), 2, "{bad:?}");
        let at = |d: &Diagnostic| d.span.map(|s| &text[s.start as usize..s.end as usize]);
        assert_eq!(bad[0].message, "`maybe` is not a truth value");
        assert_eq!(at(&bad[0]), Some("maybe"));
        assert_eq!(bad[1].code, "tablog::lfi::csv_width");
        assert_eq!(at(&bad[1]), Some("\"1\""));
    }
}
