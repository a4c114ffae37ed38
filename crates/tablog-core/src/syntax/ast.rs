//! Surface syntax tree: terms exactly as written (with spans), and the ProbLog clause forms
//! recognised in them (probabilistic facts and clauses, annotated disjunctions, tunable and
//! decision annotations, directives).

use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::source::Span;

#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    pub span: Span,
    pub kind: TermKind,
}

#[derive(Clone, Debug, PartialEq)]
pub enum TermKind {
    Var(String),
    Atom(String),
    Int(i64),
    Float(f64),
    Str(String),
    /// Functor name and arguments; lists are `'.'(Head, Tail)` ending in `[]`.
    Compound(String, Vec<Term>),
}

/// Dropping a term walks its arguments with an explicit stack: a term nested millions deep
/// (a long list, `f(f(f(...)))`) is freed without recursion.
impl Drop for Term {
    fn drop(&mut self) {
        let TermKind::Compound(_, args) = &mut self.kind else {
            return;
        };
        if args
            .iter()
            .all(|a| !matches!(a.kind, TermKind::Compound(..)))
        {
            return;
        }
        let mut stack: Vec<Term> = std::mem::take(args);
        while let Some(mut t) = stack.pop() {
            if let TermKind::Compound(_, inner) = &mut t.kind {
                stack.append(inner);
            }
        }
    }
}

impl Term {
    /// The term's kind, taken out of it (a `Term` cannot be destructured: it has a `Drop`).
    pub fn into_kind(mut self) -> TermKind {
        std::mem::replace(&mut self.kind, TermKind::Int(0))
    }

    pub fn atom(span: Span, name: &str) -> Term {
        Term {
            span,
            kind: TermKind::Atom(name.to_string()),
        }
    }

    /// `Some((name, args))` for atoms (no args) and compounds.
    pub fn callable(&self) -> Option<(&str, &[Term])> {
        match &self.kind {
            TermKind::Atom(a) => Some((a, &[])),
            TermKind::Compound(f, args) => Some((f, args)),
            _ => None,
        }
    }

    pub fn is_functor(&self, name: &str, arity: usize) -> bool {
        self.callable()
            .is_some_and(|(f, args)| f == name && args.len() == arity)
    }
}

/// Builds an operator application; grammar action helper.
pub fn op_term(span: Span, op: &str, args: Vec<Term>) -> Term {
    Term {
        span,
        kind: TermKind::Compound(op.to_string(), args),
    }
}

/// Builds `[a, b | T]` as nested `'.'/2` cells; grammar action helper.
pub fn list_term(span: Span, items: Vec<Term>, tail: Option<Term>) -> Term {
    let mut list = tail.unwrap_or_else(|| {
        Term::atom(
            Span {
                start: span.end - 1,
                ..span
            },
            "[]",
        )
    });
    for item in items.into_iter().rev() {
        let s = item.span.to(span);
        list = Term {
            span: Span {
                start: item.span.start,
                ..s
            },
            kind: TermKind::Compound(".".into(), vec![item, list]),
        };
    }
    list
}

/// The annotation before `::`.
#[derive(Clone, Debug, PartialEq)]
pub enum Annotation {
    /// A probability expression: `0.3`, `1/3`, or a variable bound by the body.
    Value(Term),
    /// `t(Init)` or `t(Init, Args...)`: a learnable parameter; `Init` may be `_`.
    Tunable { init: Term, args: Vec<Term> },
    /// `?`: a decision variable (DTProbLog).
    Decision,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Choice {
    pub annotation: Annotation,
    pub atom: Term,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Head {
    /// A plain, deterministic head.
    Plain(Term),
    /// One annotated head (`p::a`), or several (`p1::a; p2::b`, an annotated disjunction).
    Choices(Vec<Choice>),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    Clause {
        head: Head,
        body: Option<Term>,
        span: Span,
    },
    /// `:- Goal.` (or `?- Goal.`).
    Directive { goal: Term, span: Span },
}

#[derive(Clone, Debug, Default)]
pub struct Program {
    pub items: Vec<Item>,
    /// Atoms this file writes only in quotes they do not need (`'a'`, `'<'`, never `a`):
    /// ProbLog prints them with those quotes, and so do tablog's answers.
    pub quoted_atoms: Vec<String>,
}

/// Recognises the clause form of one top-level term.
pub fn classify(term: Term, errors: &mut Vec<Diagnostic>) -> Option<Item> {
    let span = term.span;
    if let TermKind::Compound(f, args) = &term.kind {
        if (f == ":-" || f == "?-") && args.len() == 1 {
            let TermKind::Compound(_, mut args) = term.into_kind() else {
                unreachable!()
            };
            return Some(Item::Directive {
                goal: args.pop().expect("one argument"),
                span,
            });
        }
        if f == ":-" && args.len() == 2 {
            let TermKind::Compound(_, mut args) = term.into_kind() else {
                unreachable!()
            };
            let body = args.pop().expect("two arguments");
            let head = classify_head(args.pop().expect("two arguments"), errors)?;
            return Some(Item::Clause {
                head,
                body: Some(body),
                span,
            });
        }
        if f == "-->" && args.len() == 2 {
            errors.push(
                Diagnostic::new(
                    ErrorClass::UnsupportedFeature,
                    "tablog::parse::dcg",
                    "DCG rules are not supported",
                )
                .at(span, "DCG rule")
                .help("write the rule with explicit difference lists"),
            );
            return None;
        }
    }
    let head = classify_head(term, errors)?;
    Some(Item::Clause {
        head,
        body: None,
        span,
    })
}

fn classify_head(term: Term, errors: &mut Vec<Diagnostic>) -> Option<Head> {
    if term.is_functor(";", 2) && contains_annotation(&term) {
        let mut choices = Vec::new();
        let mut rest = term;
        loop {
            if rest.is_functor(";", 2) {
                let TermKind::Compound(_, mut args) = rest.into_kind() else {
                    unreachable!()
                };
                let right = args.pop().expect("two arguments");
                let left = args.pop().expect("two arguments");
                choices.push(classify_choice(left, errors)?);
                rest = right;
            } else {
                choices.push(classify_choice(rest, errors)?);
                break;
            }
        }
        return Some(Head::Choices(choices));
    }
    if term.is_functor("::", 2) {
        return Some(Head::Choices(vec![classify_choice(term, errors)?]));
    }
    check_callable(&term, errors)?;
    Some(Head::Plain(term))
}

fn contains_annotation(term: &Term) -> bool {
    match term.callable() {
        Some(("::", [_, _])) => true,
        Some((";", [a, b])) => contains_annotation(a) || contains_annotation(b),
        _ => false,
    }
}

fn classify_choice(term: Term, errors: &mut Vec<Diagnostic>) -> Option<Choice> {
    let span = term.span;
    if !term.is_functor("::", 2) {
        errors.push(
            Diagnostic::new(
                ErrorClass::ParseError,
                "tablog::parse::ad_head",
                "every head of an annotated disjunction needs a probability",
            )
            .at(span, "no `P::` annotation")
            .help("write `p1::a; p2::b :- body.`"),
        );
        return None;
    }
    let TermKind::Compound(_, mut args) = term.into_kind() else {
        unreachable!()
    };
    let atom = args.pop().expect("two arguments");
    let annot = args.pop().expect("two arguments");
    check_callable(&atom, errors)?;
    let annotation = match annot.callable() {
        Some(("?", [])) => Annotation::Decision,
        Some(("t", [_, ..])) => {
            let TermKind::Compound(_, mut targs) = annot.into_kind() else {
                unreachable!()
            };
            let init = targs.remove(0);
            Annotation::Tunable { init, args: targs }
        }
        _ => Annotation::Value(annot),
    };
    Some(Choice {
        annotation,
        atom,
        span,
    })
}

fn check_callable(term: &Term, errors: &mut Vec<Diagnostic>) -> Option<()> {
    match &term.kind {
        TermKind::Atom(_) | TermKind::Compound(..) => Some(()),
        _ => {
            errors.push(
                Diagnostic::new(
                    ErrorClass::ParseError,
                    "tablog::parse::head",
                    "a clause head must be an atom or a compound term",
                )
                .at(term.span, "not callable")
                .help("heads look like `name` or `name(Args...)`"),
            );
            None
        }
    }
}
