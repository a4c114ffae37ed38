//! Owned terms for results: a ground atom of the ground program (or a parsed term) → a
//! [`Term`] value that needs no interner, plus [`Literal`], an atom with a truth value.
//!
//! Answers, decisions, worlds, proofs and learned parameter keys carry `Term`s built from the
//! ground program's encoded atoms ([`GroundProgram::key_term`]), so consumers read functors
//! and arguments instead of parsing printed names back. `Display` prints a term exactly as
//! tablog prints query names (the printer of [`crate::ir::pretty`], shared with the cell
//! terms): quoting, operators, lists, negative numbers and floats as ProbLog writes them.
//!
//! [`GroundProgram::key_term`]: crate::ground::ground_program::GroundProgram::key_term

use crate::ir::pretty::{self, Tree, View};
use crate::syntax::ast;
use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::marker::PhantomData;

/// A Prolog term. Lists are `'.'(Head, Tail)` compounds ending in the atom `[]` (printed
/// `[a, b]`); `{G}` is `'{}'(G)`; a negative number is a number, `- 1` the compound `-(1)`.
#[derive(Clone, Debug)]
pub enum Term {
    Atom(String),
    Int(i64),
    Float(f64),
    /// A double-quoted string.
    Str(String),
    /// A variable, by name: in a non-ground answer named as ProbLog names it (`X1`, ...).
    Var(String),
    /// Functor name and its arguments (at least one).
    Compound(String, Vec<Term>),
}

/// A ground atom and a truth value: a decision of a strategy, a query or a choice of a world,
/// a literal of a proof (`value` false: `\+term`).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Literal {
    pub term: Term,
    pub value: bool,
}

impl Literal {
    pub fn new(term: Term, value: bool) -> Literal {
        Literal { term, value }
    }
}

/// `term` for a true literal, `\+term` for a false one (as proofs and worlds print them).
impl fmt::Display for Literal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.value {
            write!(f, "{}", self.term)
        } else {
            write!(f, "\\+{}", self.term)
        }
    }
}

impl Term {
    pub fn atom(name: impl Into<String>) -> Term {
        Term::Atom(name.into())
    }

    /// `name(args...)`; an atom when `args` is empty.
    pub fn compound(name: impl Into<String>, args: Vec<Term>) -> Term {
        if args.is_empty() {
            Term::Atom(name.into())
        } else {
            Term::Compound(name.into(), args)
        }
    }

    /// The proper list of `items`.
    pub fn list(items: Vec<Term>) -> Term {
        items
            .into_iter()
            .rev()
            .fold(Term::atom("[]"), |tail, head| {
                Term::Compound(".".into(), vec![head, tail])
            })
    }

    /// The term a parsed term denotes (variables keep their source names).
    pub fn from_ast(t: &ast::Term) -> Term {
        match &t.kind {
            ast::TermKind::Var(v) => Term::Var(v.clone()),
            ast::TermKind::Atom(a) => Term::Atom(a.clone()),
            ast::TermKind::Int(i) => Term::Int(*i),
            ast::TermKind::Float(x) => Term::Float(*x),
            ast::TermKind::Str(s) => Term::Str(s.clone()),
            ast::TermKind::Compound(f, args) => {
                Term::compound(f.clone(), args.iter().map(Term::from_ast).collect())
            }
        }
    }

    /// `(name, arity)` of an atom or a compound; `None` for numbers, strings and variables.
    pub fn functor(&self) -> Option<(&str, usize)> {
        match self {
            Term::Atom(a) => Some((a, 0)),
            Term::Compound(f, args) => Some((f, args.len())),
            _ => None,
        }
    }

    /// The arguments of a compound (none for any other term).
    pub fn args(&self) -> &[Term] {
        match self {
            Term::Compound(_, args) => args,
            _ => &[],
        }
    }

    /// Whether the term is the atom or compound `name/arity`.
    pub fn is_functor(&self, name: &str, arity: usize) -> bool {
        self.functor() == Some((name, arity))
    }

    /// The name of an atom.
    pub fn as_atom(&self) -> Option<&str> {
        match self {
            Term::Atom(a) => Some(a),
            _ => None,
        }
    }

    pub fn as_int(&self) -> Option<i64> {
        match self {
            Term::Int(i) => Some(*i),
            _ => None,
        }
    }

    /// The elements of a proper list.
    pub fn list_items(&self) -> Option<Vec<&Term>> {
        let mut out = Vec::new();
        let mut t = self;
        loop {
            match t {
                Term::Atom(a) if a == "[]" => return Some(out),
                Term::Compound(f, args) if f == "." && args.len() == 2 => {
                    out.push(&args[0]);
                    t = &args[1];
                }
                _ => return None,
            }
        }
    }

    /// Whether no variable occurs in the term.
    pub fn is_ground(&self) -> bool {
        match self {
            Term::Var(_) => false,
            Term::Compound(_, args) => args.iter().all(Term::is_ground),
            _ => true,
        }
    }

    /// The term as it prints in an argument position, without brackets of its own: the text
    /// of `G` in `f(G)` as written (`a, b` for the conjunction, which `Display` brackets).
    pub fn argument_text(&self) -> String {
        let mut out = String::new();
        pretty::write_node(&Terms(PhantomData), &mut out, self, 999, true);
        out
    }
}

impl Term {
    /// The term as an argument of source text that reads back as this term: an operator
    /// looser than an argument is bracketed (`query((a; b))`), where answers print ProbLog's
    /// bare `a; b`.
    pub fn source_argument(&self) -> String {
        let mut out = String::new();
        pretty::write_node(&Terms(PhantomData), &mut out, self, 998, false);
        out
    }

    /// The term as the right side of `X = T` in a toplevel answer (SWI's `X = (a, b)`):
    /// in a context of priority 699, bracketed where an operator binds looser.
    pub fn binding_text(&self) -> String {
        let mut out = String::new();
        pretty::write_node(&Terms(PhantomData), &mut out, self, 699, false);
        out
    }
}

/// The printer's view of owned terms: a node is a subterm.
struct Terms<'a>(PhantomData<&'a Term>);

impl<'a> Tree for Terms<'a> {
    type Node = &'a Term;

    fn view(&self, n: &'a Term) -> View<'_> {
        match n {
            Term::Atom(a) => View::Atom(a),
            Term::Int(i) => View::Int(*i),
            Term::Float(x) => View::Float(*x),
            Term::Str(s) => View::Str(s),
            Term::Var(v) => View::NamedVar(v),
            Term::Compound(f, args) => View::Compound(f, args.len() as u32),
        }
    }

    fn arg(&self, n: &'a Term, k: u32) -> &'a Term {
        &n.args()[k as usize]
    }
}

/// As tablog prints query names. A term whose root is `\+/1` prints as the negated literal
/// `\+q` (a query `query(\+ q)`, named as ProbLog names it); inside a term, `\+(q)`.
impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        let (root, prefix) = match self {
            Term::Compound(n, args) if n == "\\+" && args.len() == 1 => (&args[0], "\\+"),
            t => (t, ""),
        };
        out.push_str(prefix);
        pretty::write_node(&Terms(PhantomData), &mut out, root, 1200, false);
        f.write_str(&out)
    }
}

/// Structural equality; floats are equal when their bits are (so `Eq` and `Hash` hold).
impl PartialEq for Term {
    fn eq(&self, other: &Term) -> bool {
        match (self, other) {
            (Term::Atom(a), Term::Atom(b))
            | (Term::Str(a), Term::Str(b))
            | (Term::Var(a), Term::Var(b)) => a == b,
            (Term::Int(a), Term::Int(b)) => a == b,
            (Term::Float(a), Term::Float(b)) => a.to_bits() == b.to_bits(),
            (Term::Compound(f, a), Term::Compound(g, b)) => f == g && a == b,
            _ => false,
        }
    }
}

impl Eq for Term {}

impl Hash for Term {
    fn hash<H: Hasher>(&self, h: &mut H) {
        std::mem::discriminant(self).hash(h);
        match self {
            Term::Atom(a) | Term::Str(a) | Term::Var(a) => a.hash(h),
            Term::Int(i) => i.hash(h),
            Term::Float(x) => x.to_bits().hash(h),
            Term::Compound(f, args) => {
                f.hash(h);
                args.hash(h);
            }
        }
    }
}

/// The standard order of terms: variables < numbers < atoms < strings < compounds; numbers
/// by value (a float before an equal integer), compounds by arity, then name, then arguments.
impl Ord for Term {
    fn cmp(&self, other: &Term) -> Ordering {
        let rank = |t: &Term| match t {
            Term::Var(_) => 0,
            Term::Int(_) | Term::Float(_) => 1,
            Term::Atom(_) => 3,
            Term::Str(_) => 4,
            Term::Compound(..) => 5,
        };
        match (self, other) {
            (Term::Var(a), Term::Var(b))
            | (Term::Atom(a), Term::Atom(b))
            | (Term::Str(a), Term::Str(b)) => a.cmp(b),
            (Term::Int(_) | Term::Float(_), Term::Int(_) | Term::Float(_)) => {
                // (value, float first, exact integer): a total order also past 2^53.
                let key = |t: &Term| match *t {
                    Term::Int(i) => (i as f64, 1, i),
                    Term::Float(x) => (x, 0, 0),
                    _ => unreachable!("numbers only"),
                };
                let ((x, kx, ix), (y, ky, iy)) = (key(self), key(other));
                x.total_cmp(&y).then(kx.cmp(&ky)).then(ix.cmp(&iy))
            }
            (Term::Compound(f, a), Term::Compound(g, b)) => a
                .len()
                .cmp(&b.len())
                .then_with(|| f.cmp(g))
                .then_with(|| a.cmp(b)),
            _ => rank(self).cmp(&rank(other)),
        }
    }
}

/// One query answer: the ground atom (`\+(A)` for a negated query) and its probability.
#[derive(Clone, Debug, PartialEq)]
pub struct Answer {
    pub term: Term,
    pub probability: f64,
}

impl Answer {
    /// The answer as tablog prints it (`burglary`, `\+alarm`, `p(1,[a, b])`).
    pub fn name(&self) -> String {
        self.term.to_string()
    }
}

impl PartialOrd for Term {
    fn partial_cmp(&self, other: &Term) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

#[cfg(test)]
mod tests {
    use super::Term;
    use crate::source::FileId;
    use crate::syntax;

    fn parse(text: &str) -> Term {
        let t = syntax::parse_term(FileId(0), text).unwrap_or_else(|e| panic!("{text}: {e:?}"));
        Term::from_ast(&t)
    }

    #[test]
    fn a_negated_root_prints_as_a_negated_query() {
        assert_eq!(parse("\\+ a").to_string(), "\\+a");
        assert_eq!(parse("\\+ (a, b)").to_string(), "\\+(a, b)");
        assert_eq!(parse("f(\\+ a)").to_string(), "f(\\+(a))");
    }

    #[test]
    fn argument_text_drops_only_the_outer_brackets() {
        assert_eq!(parse("(a, b)").to_string(), "(a, b)");
        assert_eq!(parse("(a, b)").argument_text(), "a, b");
        assert_eq!(parse("(a, (b ; c))").argument_text(), "a, (b; c)");
        assert_eq!(parse("(a :- b)").argument_text(), ":-(a,b)");
        assert_eq!(parse("f(X) = f(1)").argument_text(), "f(X)=f(1)");
    }

    #[test]
    fn binding_text_brackets_looser_operators() {
        assert_eq!(parse("(a, b)").binding_text(), "(a, b)");
        assert_eq!(parse("(a :- b)").binding_text(), ":-(a,b)");
        assert_eq!(parse("[a, b]").binding_text(), "[a, b]");
        assert_eq!(parse("f(X) = f(1)").binding_text(), "(f(X)=f(1))");
        assert_eq!(parse("1 + 2").binding_text(), "1+2");
        assert_eq!(parse("-1").binding_text(), "-1");
    }

    #[test]
    fn functor_args_and_lists() {
        let t = parse("p(1, [a, b], \"s\")");
        assert_eq!(t.functor(), Some(("p", 3)));
        assert_eq!(t.args()[0].as_int(), Some(1));
        let items = t.args()[1].list_items().expect("a proper list");
        assert_eq!(items, [&Term::atom("a"), &Term::atom("b")]);
        assert_eq!(
            Term::list(vec![Term::atom("a"), Term::atom("b")]),
            t.args()[1]
        );
        assert_eq!(t.args()[2], Term::Str("s".into()));
        assert_eq!(Term::atom("a").args(), &[] as &[Term]);
    }

    #[test]
    fn equality_hash_and_order_treat_floats_by_bits() {
        use std::collections::HashSet;
        let set: HashSet<Term> = [Term::Float(0.0), Term::Float(-0.0), Term::Float(0.0)].into();
        assert_eq!(set.len(), 2);
        let mut terms = [
            parse("f(a)"),
            Term::atom("b"),
            Term::Int(2),
            Term::Float(2.0),
            Term::Var("X".into()),
            Term::Str("s".into()),
            Term::Int(1),
        ];
        terms.sort();
        let printed: Vec<String> = terms.iter().map(Term::to_string).collect();
        assert_eq!(printed, ["X", "1", "2.0", "2", "b", "\"s\"", "f(a)"]);
    }
}
