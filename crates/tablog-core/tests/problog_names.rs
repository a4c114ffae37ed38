//! ProbLog's names for the free variables of non-ground answers (`ground/problog_names.rs`):
//! replayed where the module follows the derivation, tablog's own where it does not, and never
//! a crash on a derivation too deep to replay.

use std::path::Path;
use tablog_core::session::{RunOptions, Session};

fn names(program: &str) -> Vec<String> {
    let mut session = Session::new();
    session
        .load_source("t.pl", program, Path::new("."))
        .expect("loads");
    let answers = session
        .probabilities(&RunOptions::default())
        .expect("answers");
    answers.results.iter().map(|a| a.name()).collect()
}

#[test]
fn names_follow_problogs_allocation() {
    // ProbLog 2.3 prints exactly these names (tests/golden/conformance/nonground_numbering.pl).
    let got = names("q(X, X).\nt(X) :- X = f(_, Y), Y = g(_).\nquery(q(_, _)). query(t(_)).");
    assert_eq!(got, ["q(X2,X2)", "t(f(X9,g(X8)))"]);
}

#[test]
fn a_derivation_it_does_not_replay_keeps_tablogs_names() {
    // 300 nested calls (past the interpreter's depth) and findall/3: tablog's numbering,
    // on a test thread's small stack, without overflowing it.
    let list = vec!["a"; 300].join(",");
    let program = format!(
        "last([X], X, _).\nlast([_|T], X, Y) :- last(T, X, Y).\n\
             all(L, _) :- findall(X, member(X, [a, b]), L).\n\
             query(last([{list}], _, _)). query(all(_, _))."
    );
    let got = names(&format!(":- use_module(library(lists)).\n{program}"));
    assert_eq!(
        got,
        [
            "all([a, b],X3)",
            "last([{list}],a,X3)"
                .replace("{list}", &vec!["a"; 300].join(", "))
                .as_str()
        ]
    );
}
