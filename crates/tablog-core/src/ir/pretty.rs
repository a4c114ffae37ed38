//! Printing terms as ProbLog prints them: `f(a,b)`, lists as `[a, b]`, floats with a decimal
//! point (`2.0`), atoms quoted only when needed, operators infix with minimal parentheses.

use super::symbol::{sym, Interner};
use super::term::Cell;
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

/// Writes an atom name, quoted if it would not read back as the same atom. A name that carries
/// its own quotes (`'ann'`, the text cells of `csv_load/2`, named as ProbLog names them) is
/// written as it is, as ProbLog writes it.
pub fn write_atom(out: &mut String, name: &str) {
    let carries_quotes = name.len() >= 2
        && name.starts_with('\'')
        && name.ends_with('\'')
        && !name[1..name.len() - 1].contains(['\'', '\\', '\n']);
    if carries_quotes {
        out.push_str(name);
        return;
    }
    let plain = name.chars().next().is_some_and(|c| c.is_ascii_lowercase())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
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

/// Prints terms stored as cells (a clause template or the engine heap).
pub struct TermPrinter<'a> {
    pub cells: &'a [Cell],
    pub interner: &'a Interner,
}

impl TermPrinter<'_> {
    pub fn to_string(&self, root: u32) -> String {
        let mut out = String::new();
        self.write(&mut out, root, 1200);
        out
    }

    fn deref(&self, mut i: u32) -> u32 {
        loop {
            match self.cells[i as usize] {
                Cell::Ref(j) if j != i => i = j,
                _ => return i,
            }
        }
    }

    pub fn write(&self, out: &mut String, idx: u32, max_priority: u32) {
        let idx = self.deref(idx);
        match self.cells[idx as usize] {
            Cell::Ref(v) => {
                let _ = write!(out, "_{v}");
            }
            Cell::Var(v) => {
                let _ = write!(out, "_V{v}");
            }
            Cell::Atom(a) => {
                let name = self.interner.name(a);
                if max_priority < 999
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
            Cell::Int(i) => {
                let _ = write!(out, "{i}");
            }
            Cell::Float(x) => out.push_str(&format_float(x)),
            Cell::Str(s) => {
                out.push('"');
                for c in self.interner.name(s).chars() {
                    match c {
                        '"' => out.push_str("\\\""),
                        '\\' => out.push_str("\\\\"),
                        '\n' => out.push_str("\\n"),
                        c => out.push(c),
                    }
                }
                out.push('"');
            }
            Cell::Functor(f, n) => self.write_compound(out, idx, f, n, max_priority),
        }
    }

    fn write_compound(
        &self,
        out: &mut String,
        idx: u32,
        f: super::symbol::Sym,
        n: u32,
        max_priority: u32,
    ) {
        let arg = |k: u32| idx + 1 + k;
        if f == sym::DOT && n == 2 {
            return self.write_list(out, idx);
        }
        let name = self.interner.name(f);
        if f == sym::CURLY && n == 1 {
            out.push('{');
            self.write(out, arg(0), 1200);
            out.push('}');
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
                let open = (p > max_priority && !bare) || (name == "," && max_priority != 1000);
                if open {
                    out.push('(');
                }
                self.write(out, arg(0), lp);
                let alpha = name.chars().all(|c| c.is_ascii_alphabetic());
                match name {
                    "," => out.push_str(", "),
                    ";" => out.push_str("; "),
                    _ if alpha => {
                        let _ = write!(out, " {name} ");
                    }
                    _ => out.push_str(name),
                }
                self.write(out, arg(1), rp);
                if open {
                    out.push(')');
                }
                return;
            }
        }
        if n == 1 {
            if let Some((p, ap)) = prefix(name) {
                let open = p > max_priority;
                if open {
                    out.push('(');
                }
                out.push_str(name);
                let a = self.deref(arg(0));
                let needs_space = name.chars().all(|c| c.is_ascii_alphabetic())
                    || matches!(self.cells[a as usize], Cell::Int(_) | Cell::Float(_))
                    || matches!(self.cells[a as usize], Cell::Atom(s) if self.interner.name(s).chars().all(is_symbol_char))
                    || matches!(self.cells[a as usize], Cell::Functor(g, 1|2) if prefix(self.interner.name(g)).is_some() || infix(self.interner.name(g)).is_some());
                if needs_space {
                    out.push(' ');
                }
                self.write(out, arg(0), ap);
                if open {
                    out.push(')');
                }
                return;
            }
        }
        write_atom(out, name);
        out.push('(');
        for k in 0..n {
            if k > 0 {
                out.push(',');
            }
            self.write(out, arg(k), 999);
        }
        out.push(')');
    }

    fn write_list(&self, out: &mut String, mut idx: u32) {
        out.push('[');
        let mut first = true;
        loop {
            if !first {
                out.push_str(", ");
            }
            first = false;
            self.write(out, idx + 1, 999);
            let tail = self.deref(idx + 2);
            match self.cells[tail as usize] {
                Cell::Functor(f, 2) if f == sym::DOT => idx = tail,
                Cell::Atom(a) if a == sym::NIL => break,
                _ => {
                    out.push_str(" | ");
                    self.write(out, tail, 999);
                    break;
                }
            }
        }
        out.push(']');
    }
}

/// The clauses of `keys` (sorted by name, then arity) as a listing: a `% name/arity` line,
/// then each clause as ProbLog prints it. Used by `--dump ir` and the REPL's `:listing`.
pub fn listing(prog: &super::program::Program, mut keys: Vec<super::term::PredKey>) -> String {
    keys.sort_by(|a, b| {
        (prog.interner.name(a.name), a.arity).cmp(&(prog.interner.name(b.name), b.arity))
    });
    let mut out = String::new();
    for key in keys {
        let _ = writeln!(out, "% {}/{}", prog.interner.name(key.name), key.arity);
        for &c in prog.clauses_of(key) {
            let clause = &prog.clauses[c as usize];
            let p = TermPrinter {
                cells: &clause.template.cells,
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
