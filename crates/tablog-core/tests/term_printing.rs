//! Owned terms against the engine's own encodings: a `Term` prints as the cell printer prints
//! the same term on the heap, and a ground term's key turns back into the same `Term` (and is
//! found again from it).

use tablog_core::ground::heap::{Heap, KeyStore};
use tablog_core::ir::pretty::TermPrinter;
use tablog_core::ir::symbol::Interner;
use tablog_core::ir::term::Cell;
use tablog_core::source::FileId;
use tablog_core::syntax;
use tablog_core::Term;

fn parse(text: &str) -> Term {
    let t = syntax::parse_term(FileId(0), text).unwrap_or_else(|e| panic!("{text}: {e:?}"));
    Term::from_ast(&t)
}

/// `t` on a heap, as the engine builds it.
fn push(t: &Term, heap: &mut Heap, names: &mut Interner) -> u32 {
    match t {
        Term::Atom(a) => heap.push(Cell::Atom(names.intern(a))),
        Term::Int(i) => heap.push(Cell::Int(*i)),
        Term::Float(x) => heap.push(Cell::Float(*x)),
        Term::Str(s) => heap.push(Cell::Str(names.intern(s))),
        Term::Var(_) => heap.new_var(),
        Term::Compound(f, args) => {
            let args: Vec<u32> = args.iter().map(|a| push(a, heap, names)).collect();
            let f = names.intern(f);
            heap.compound(f, &args)
        }
    }
}

const TERMS: &[&str] = &[
    "f(a,b)",
    "[1, 2, 3]",
    "[a|b]",
    "[[a], []]",
    "'A b'",
    "'it\\'s'",
    "'ann'(x)",
    "- 1",
    "-1",
    "-(-(1))",
    "-(-1)",
    "1 - (-1)",
    "(a :- b)",
    "(a, b)",
    "(a ; b)",
    "f((a, b))",
    "f((a ; b), c)",
    "((a ; b), c)",
    "f((a :- b))",
    "\\+(a)",
    "f(\\+ a)",
    "t(\\+ (a, b))",
    "{a, b}",
    "\"say \\\"hi\\\"\"",
    "1.0e10",
    "f(2.5, 1.0e-7, 3.0)",
    "f(-)",
    "f(-, +)",
    "- (+)",
    "- a",
    "a = (\\+ b)",
    "X is 1 + 2 * 3",
    "(a -> b ; c)",
    "f((a -> b))",
    "f(a:b:c)",
    "2 ** (3 ^ 4)",
    "a mod b",
    "[]",
    "'[]'",
    "{}",
    "'hello world'(x)",
    "f(x, 'Y', _Z, \"\")",
];

#[test]
fn terms_print_as_the_cell_printer_prints_them() {
    for text in TERMS {
        let term = parse(text);
        let mut names = Interner::new();
        let mut heap = Heap::default();
        let root = push(&term, &mut heap, &mut names);
        let cells = TermPrinter {
            cells: &heap.cells,
            ground: &[],
            interner: &names,
        }
        .to_string(root);
        if term.is_ground() && !term.is_functor("\\+", 1) {
            assert_eq!(term.to_string(), cells, "{text}");
        }
        // The key round trip gives the same term, and the key is found again.
        let mut keys = KeyStore::default();
        let key = keys.encode(&heap, root);
        let back = keys.term(key, &names, &|n| format!("_{n}"));
        if term.is_ground() {
            assert_eq!(back, term, "{text}");
            assert_eq!(keys.find(&term, &names), Some(key), "{text}");
        } else {
            assert_eq!(keys.find(&term, &names), None, "{text}");
        }
    }
}
