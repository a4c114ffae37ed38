//! Printing terms as ProbLog prints them: `f(a,b)`, lists as `[a, b]`, floats with a decimal
//! point (`2.0`), atoms quoted only when needed, operators infix with minimal parentheses.

use super::symbol::Interner;
use super::term::{Cell, GROUND_BASE};
use std::fmt::Write;

/// Formats a float like ProbLog (Python's `repr`: shortest round-trip digits, exponent form
/// below 1e-4 and from 1e16, `.0` for integral values).
pub fn format_float(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0.0".into()
        } else {
            "0.0".into()
        };
    }
    let sci = format!("{x:e}");
    let (mantissa, exp) = sci.split_once('e').expect("exponent form");
    let exp: i32 = exp.parse().expect("integer exponent");
    if !(-4..16).contains(&exp) {
        return format!(
            "{mantissa}e{}{:02}",
            if exp < 0 { '-' } else { '+' },
            exp.abs()
        );
    }
    let s = format!("{x}");
    if s.contains('.') {
        s
    } else {
        format!("{s}.0")
    }
}

/// ProbLog rounds every float constant to 15 decimal places (`round(value, 15)` in Python).
pub fn problog_round(x: f64) -> f64 {
    if !x.is_finite() || x.abs() >= 1e16 {
        return x;
    }
    format!("{x:.15}").parse().unwrap_or(x)
}

/// C's `%.{prec}g`.
pub fn format_g(x: f64, prec: usize) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let exp = x.abs().log10().floor() as i32;
    // Rounding may push the exponent up (9.99.. -> 10); recompute from the rounded mantissa.
    let sci = format!("{:.*e}", prec.saturating_sub(1), x);
    let (mantissa, e) = sci.split_once('e').expect("exponent form");
    let e: i32 = e.parse().unwrap_or(exp);
    if e < -4 || e >= prec as i32 {
        let m = trim_zeros(mantissa);
        format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    } else {
        let decimals = (prec as i32 - 1 - e).max(0) as usize;
        trim_zeros(&format!("{:.*}", decimals, x)).to_string()
    }
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

fn is_symbol_char(c: char) -> bool {
    "+-*/\\^<>=~:.?@#&$".contains(c)
}

/// The atom a name that carries its own quotes reads as (`ann` for `'ann'`), or `None`.
pub fn carried_quotes(name: &str) -> Option<&str> {
    let inner = name.strip_prefix('\'')?.strip_suffix('\'')?;
    (!inner.contains(['\'', '\\', '\n'])).then_some(inner)
}

/// Writes an atom name, quoted if it would not read back as the same atom. A name that carries
/// its own quotes (`'ann'`, the text cells of `csv_load/2`, named as ProbLog names them) is
/// written as it is, as ProbLog writes it.
pub fn write_atom(out: &mut String, name: &str) {
    if carried_quotes(name).is_some() {
        out.push_str(name);
        return;
    }
    // As the lexer reads a name (`syntax::token`): a lowercase letter, then letters, digits
    // and `_`, in any script.
    let plain = name.chars().next().is_some_and(char::is_lowercase)
        && name.chars().all(|c| c.is_alphanumeric() || c == '_');
    let symbolic = !name.is_empty() && name.chars().all(is_symbol_char);
    if plain || symbolic || matches!(name, "[]" | "!" | ";" | "{}") {
        out.push_str(name);
        return;
    }
    out.push('\'');
    for c in name.chars() {
        match c {
            '\'' => out.push_str("\\'"),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c => out.push(c),
        }
    }
    out.push('\'');
}

/// Infix operator priority and associativity for printing, `None` if not infix.
fn infix(name: &str) -> Option<(u32, u32, u32)> {
    // (priority, max left priority, max right priority)
    let (p, kind) = match name {
        ";" | "|" => (1100, "xfy"),
        "->" | "*->" => (1050, "xfy"),
        "," => (1000, "xfy"),
        "::" => (1000, "xfx"),
        "=" | "\\=" | "==" | "\\==" | "@<" | "@>" | "@=<" | "@>=" | "=.." | "is" | "=:="
        | "=\\=" | "<" | ">" | "=<" | ">=" => (700, "xfx"),
        ":" => (600, "xfy"),
        "+" | "-" | "/\\" | "\\/" | "xor" => (500, "yfx"),
        "*" | "/" | "//" | "mod" | "rem" | "div" | "rdiv" | "<<" | ">>" => (400, "yfx"),
        "**" => (200, "xfx"),
        "^" => (200, "xfy"),
        _ => return None,
    };
    Some(match kind {
        "xfx" => (p, p - 1, p - 1),
        "xfy" => (p, p - 1, p),
        _ => (p, p, p - 1),
    })
}

fn prefix(name: &str) -> Option<(u32, u32)> {
    match name {
        "-" | "+" | "\\" => Some((200, 200)),
        ":-" | "?-" => Some((1200, 1199)),
        _ => None,
    }
}

/// What the printer sees of one node of a term: the same printer serves the cells of a
/// clause template or the engine heap ([`TermPrinter`]) and the owned [`crate::term::Term`].
pub(crate) enum View<'a> {
    /// A template variable (`_V3`), an unbound heap cell (`_17`), or a named variable.
    TemplateVar(u32),
    HeapVar(u32),
    NamedVar(&'a str),
    Atom(&'a str),
    Int(i64),
    Float(f64),
    Str(&'a str),
    /// Functor name and arity; the arguments come from [`Tree::arg`].
    Compound(&'a str, u32),
}

/// A term store the printer can walk: `Node` names one (dereferenced) node.
pub(crate) trait Tree {
    type Node: Copy;
    fn view(&self, n: Self::Node) -> View<'_>;
    /// Argument `k` (from 0) of a compound node.
    fn arg(&self, n: Self::Node, k: u32) -> Self::Node;
}

/// Writes `node` of `tree` in a context of priority `max_priority` (1200 at the top, 999 for
/// an argument). With `bare`, the node itself gets no parentheses even where the context
/// would need them (its subterms still do): the text of an argument without its brackets.
pub(crate) fn write_node<T: Tree>(
    tree: &T,
    out: &mut String,
    node: T::Node,
    max_priority: u32,
    bare: bool,
) {
    Printer { tree }.write(out, node, max_priority, !bare);
}

struct Printer<'t, T> {
    tree: &'t T,
}

/// One step of the printer's explicit work stack (a term as deep as memory allows prints
/// without recursing on its depth).
enum Step<'t, N> {
    /// Write a node in a context of the given priority; `bool`: it may get parentheses.
    Node(N, u32, bool),
    Text(&'static str),
    /// An alphabetic infix operator with its spaces (` is `).
    Word(&'t str),
    /// A symbolic infix operator, written as it is (`=`, `->`).
    Symbol(&'t str),
    /// The rest of a list after the element of this `'.'/2` cell.
    ListRest(N),
}

impl<'t, T: Tree> Printer<'t, T> {
    fn write(&self, out: &mut String, node: T::Node, max_priority: u32, may_open: bool) {
        let mut steps = vec![Step::Node(node, max_priority, may_open)];
        while let Some(step) = steps.pop() {
            match step {
                Step::Node(node, max_priority, may_open) => {
                    self.write_node(out, &mut steps, node, max_priority, may_open)
                }
                Step::Text(text) => out.push_str(text),
                Step::Word(name) => {
                    let _ = write!(out, " {name} ");
                }
                Step::Symbol(name) => out.push_str(name),
                Step::ListRest(cell) => {
                    let tail = self.tree.arg(cell, 1);
                    match self.tree.view(tail) {
                        View::Compound(".", 2) => {
                            out.push_str(", ");
                            steps.push(Step::ListRest(tail));
                            steps.push(Step::Node(self.tree.arg(tail, 0), 999, true));
                        }
                        View::Atom("[]") => out.push(']'),
                        _ => {
                            out.push_str(" | ");
                            steps.push(Step::Text("]"));
                            steps.push(Step::Node(tail, 999, true));
                        }
                    }
                }
            }
        }
    }

    /// Writes what comes before a node's first subterm and pushes the rest as steps.
    fn write_node(
        &self,
        out: &mut String,
        steps: &mut Vec<Step<'t, T::Node>>,
        node: T::Node,
        max_priority: u32,
        may_open: bool,
    ) {
        match self.tree.view(node) {
            View::HeapVar(v) => {
                let _ = write!(out, "_{v}");
            }
            View::TemplateVar(v) => {
                let _ = write!(out, "_V{v}");
            }
            View::NamedVar(name) => out.push_str(name),
            View::Atom(name) => {
                if may_open
                    && max_priority < 999
                    && (infix(name).is_some() || prefix(name).is_some())
                    && name != "[]"
                {
                    out.push('(');
                    write_atom(out, name);
                    out.push(')');
                } else {
                    write_atom(out, name);
                }
            }
            View::Int(i) => {
                let _ = write!(out, "{i}");
            }
            View::Float(x) => out.push_str(&format_float(x)),
            View::Str(s) => {
                out.push('"');
                for c in s.chars() {
                    match c {
                        '"' => out.push_str("\\\""),
                        '\\' => out.push_str("\\\\"),
                        '\n' => out.push_str("\\n"),
                        c => out.push(c),
                    }
                }
                out.push('"');
            }
            View::Compound(name, n) => {
                self.write_compound(out, steps, node, name, n, max_priority, may_open)
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn write_compound(
        &self,
        out: &mut String,
        steps: &mut Vec<Step<'t, T::Node>>,
        node: T::Node,
        name: &'t str,
        n: u32,
        max_priority: u32,
        may_open: bool,
    ) {
        let arg = |k: u32| self.tree.arg(node, k);
        if name == "." && n == 2 {
            out.push('[');
            steps.push(Step::ListRest(node));
            steps.push(Step::Node(arg(0), 999, true));
            return;
        }
        if name == "{}" && n == 1 {
            out.push('{');
            steps.push(Step::Text("}"));
            steps.push(Step::Node(arg(0), 1200, true));
            return;
        }
        if n == 2 {
            if let Some((p, lp, rp)) = infix(name) {
                // As ProbLog prints them: `a; b` and `a->b` bare in argument positions.
                let bare = matches!(name, ";" | "->" | "*->") && max_priority == 999;
                // The left operand of `,` is printed below argument priority, so that a `;`
                // there keeps its parentheses: `((a; b), c)`.
                let lp = if name == "," { lp - 1 } else { lp };
                // ProbLog parenthesises every conjunction except a `,` chain's tail.
                let open = may_open
                    && ((p > max_priority && !bare) || (name == "," && max_priority != 1000));
                if open {
                    out.push('(');
                    steps.push(Step::Text(")"));
                }
                steps.push(Step::Node(arg(1), rp, true));
                let alpha = name.chars().all(|c| c.is_ascii_alphabetic());
                steps.push(match name {
                    "," => Step::Text(", "),
                    ";" => Step::Text("; "),
                    _ if alpha => Step::Word(name),
                    _ => Step::Symbol(name),
                });
                steps.push(Step::Node(arg(0), lp, true));
                return;
            }
        }
        if n == 1 {
            if let Some((p, ap)) = prefix(name) {
                let open = may_open && p > max_priority;
                if open {
                    out.push('(');
                    steps.push(Step::Text(")"));
                }
                out.push_str(name);
                let needs_space = name.chars().all(|c| c.is_ascii_alphabetic())
                    || match self.tree.view(arg(0)) {
                        View::Int(_) | View::Float(_) => true,
                        View::Atom(s) => s.chars().all(is_symbol_char),
                        View::Compound(g, 1 | 2) => prefix(g).is_some() || infix(g).is_some(),
                        _ => false,
                    };
                if needs_space {
                    out.push(' ');
                }
                steps.push(Step::Node(arg(0), ap, true));
                return;
            }
        }
        write_atom(out, name);
        out.push('(');
        steps.push(Step::Text(")"));
        for k in (0..n).rev() {
            steps.push(Step::Node(arg(k), 999, true));
            if k > 0 {
                steps.push(Step::Text(","));
            }
        }
    }
}

/// Prints terms stored as cells (a clause template, or the engine heap with its persistent
/// ground area, addressed from [`GROUND_BASE`]).
pub struct TermPrinter<'a> {
    pub cells: &'a [Cell],
    pub ground: &'a [Cell],
    pub interner: &'a Interner,
}

impl TermPrinter<'_> {
    pub fn to_string(&self, root: u32) -> String {
        let mut out = String::new();
        self.write(&mut out, root, 1200);
        out
    }

    fn cell(&self, i: u32) -> Cell {
        if i < GROUND_BASE {
            self.cells[i as usize]
        } else {
            self.ground[(i - GROUND_BASE) as usize]
        }
    }

    fn deref(&self, mut i: u32) -> u32 {
        loop {
            match self.cell(i) {
                Cell::Ref(j) if j != i => i = j,
                _ => return i,
            }
        }
    }

    pub fn write(&self, out: &mut String, idx: u32, max_priority: u32) {
        write_node(self, out, self.deref(idx), max_priority, false);
    }
}

impl Tree for TermPrinter<'_> {
    type Node = u32;

    fn view(&self, i: u32) -> View<'_> {
        match self.cell(i) {
            Cell::Ref(v) => View::HeapVar(v),
            Cell::Var(v) => View::TemplateVar(v),
            Cell::Atom(a) => View::Atom(self.interner.written_name(a)),
            Cell::Int(i) => View::Int(i),
            Cell::Float(x) => View::Float(x),
            Cell::Str(s) => View::Str(self.interner.name(s)),
            Cell::Functor(f, n) => View::Compound(self.interner.name(f), n),
        }
    }

    fn arg(&self, i: u32, k: u32) -> u32 {
        self.deref(i + 1 + k)
    }
}

/// The clauses of `keys` (sorted by name, then arity) as a listing: a `% name/arity` line,
/// then each clause as ProbLog prints it. Used by `--dump ir` and the REPL's `:listing`.
/// The clauses of `keys`, in name order, one `% name/arity` header each. A probabilistic
/// clause (lowered to a body with `'$choice'/5`) is shown as its source text, which
/// `source_text` gives for a span (an annotated disjunction once per predicate); without
/// one, or for the other clauses, the lowered clause is printed.
pub fn listing(
    prog: &super::program::Program,
    mut keys: Vec<super::term::PredKey>,
    source_text: &dyn Fn(crate::source::Span) -> Option<String>,
) -> String {
    keys.sort_by(|a, b| {
        (prog.interner.name(a.name), a.arity).cmp(&(prog.interner.name(b.name), b.arity))
    });
    let mut out = String::new();
    for key in keys {
        let _ = writeln!(out, "% {}/{}", prog.interner.name(key.name), key.arity);
        let mut shown_sources = Vec::new();
        for &c in prog.clauses_of(key) {
            let clause = &prog.clauses[c as usize];
            let cells = &clause.template.cells;
            let choice = cells.windows(2).find_map(|w| match w {
                [Cell::Functor(f, 5), Cell::Int(source)] if *f == super::symbol::sym::CHOICE => {
                    usize::try_from(*source).ok()
                }
                _ => None,
            });
            if let Some(source) = choice.and_then(|s| prog.choices.get(s)) {
                if let Some(text) = source_text(source.span) {
                    if !shown_sources.contains(&source.span) {
                        shown_sources.push(source.span);
                        let text = text.trim_end();
                        let end = if text.ends_with('.') { "" } else { "." };
                        let _ = writeln!(out, "{text}{end}");
                    }
                    continue;
                }
            }
            let p = TermPrinter {
                cells: &clause.template.cells,
                ground: &[],
                interner: &prog.interner,
            };
            match clause.body {
                Some(b) => {
                    let _ = writeln!(out, "{} :- {}.", p.to_string(clause.head), p.to_string(b));
                }
                None => {
                    let _ = writeln!(out, "{}.", p.to_string(clause.head));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{format_float, format_g, problog_round, write_atom};

    #[test]
    fn floats_print_like_python_repr() {
        assert_eq!(format_float(2.0), "2.0");
        assert_eq!(format_float(1e10), "10000000000.0");
        assert_eq!(format_float(1e20), "1e+20");
        assert_eq!(format_float(1e-5), "1e-05");
        assert_eq!(format_float(std::f64::consts::PI), "3.141592653589793");
        assert_eq!(format_float(problog_round(2.0 / 3.0)), "0.666666666666667");
    }

    #[test]
    fn probabilities_print_like_percent_8g() {
        assert_eq!(format_g(0.7000000000000001, 8), "0.7");
        assert_eq!(format_g(1.0, 8), "1");
        assert_eq!(format_g(0.09090909090909091, 8), "0.090909091");
        assert_eq!(format_g(1.5e-9, 8), "1.5e-09");
    }

    #[test]
    fn atoms_are_quoted_only_when_needed() {
        let show = |a: &str| {
            let mut s = String::new();
            write_atom(&mut s, a);
            s
        };
        assert_eq!(show("foo_Bar1"), "foo_Bar1");
        assert_eq!(show("=.."), "=..");
        assert_eq!(show("[]"), "[]");
        assert_eq!(show("A b"), "'A b'");
        assert_eq!(show("it's"), "'it\\'s'");
    }
}

#[cfg(test)]
mod deep_terms {
    use super::TermPrinter;
    use crate::ir::symbol::Interner;
    use crate::ir::term::Cell;

    /// A term nested a million deep (`f(g(f(...[a|b]...)))`, operators included) prints on a
    /// test thread's small stack: the printer keeps its own work stack.
    #[test]
    fn a_million_deep_term_prints_without_recursion() {
        let mut interner = Interner::new();
        let (f, minus, a) = (
            interner.intern("f"),
            interner.intern("-"),
            interner.intern("a"),
        );
        let depth = 1_000_000u32;
        let mut cells = Vec::new();
        for k in 0..depth {
            let functor = if k % 2 == 0 { f } else { minus };
            let here = cells.len() as u32;
            cells.push(Cell::Functor(functor, 2));
            cells.push(Cell::Atom(a));
            cells.push(Cell::Ref(here + 3));
        }
        cells.push(Cell::Atom(a));
        let printer = TermPrinter {
            cells: &cells,
            ground: &[],
            interner: &interner,
        };
        let text = printer.to_string(0);
        assert!(text.starts_with("f(a,a-f(a,a-f(a,"), "{}", &text[..40]);
        assert!(text.trim_end_matches(')').ends_with(",a-a"));
        assert_eq!(text.matches('(').count(), depth as usize / 2);
    }
}
