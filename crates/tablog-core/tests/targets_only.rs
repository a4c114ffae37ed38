//! `CompileOptions::targets_only`: atoms that are no target lose their BDDs once their last
//! user is compiled, and the dead nodes are collected within a small node budget.

use std::path::Path;
use tablog_core::circuit::{self, CompileOptions};
use tablog_core::session::{RunOptions, Session};
use tablog_core::Term;

/// A chain `c(k) :- c(k-1), m(k)` whose every link rebuilds the chain below it (each new
/// variable lands under the ones before), so that the arena fills with dead chains
/// quadratically while the live BDDs stay linear; `m(k)` is `a(k)` written as two bodies.
fn chain(n: usize) -> String {
    let mut s = String::from("c(0).\n");
    for k in 1..=n {
        s.push_str(&format!(
            "0.5::a({k}). 0.5::b({k}).\nm({k}) :- a({k}), b({k}).\nm({k}) :- a({k}), \\+b({k}).\n\
             c({k}) :- c({}), m({k}).\n",
            k - 1
        ));
    }
    s.push_str(&format!("query(c({n})).\n"));
    s
}

fn options(targets_only: bool, max_nodes: usize) -> CompileOptions {
    CompileOptions {
        targets_only,
        max_nodes,
        reproducible: true,
        ..CompileOptions::default()
    }
}

#[test]
fn dropped_atoms_let_a_chain_compile_within_a_small_budget() {
    let n = 300;
    let mut session = Session::new();
    session
        .load_source("chain.pl", &chain(n), Path::new("."))
        .expect("parses");
    let (gp, _) = session.ground(&RunOptions::default()).expect("grounds");
    let atom = |name: &str, k: i64| {
        gp.atom_node(&Term::compound(name, vec![Term::Int(k)]))
            .expect("called")
    };
    let budget = 20_000;
    // Without dropping, the dead chains alone are about n²/2 = 45k nodes: over the budget.
    assert!(circuit::compile(&gp, &options(false, budget)).is_err());
    let lean = circuit::compile(&gp, &options(true, budget)).expect("fits the budget");
    let full = circuit::compile(&gp, &options(false, 10_000_000)).expect("compiles");
    assert!(lean.targets_only && !full.targets_only);
    let middle = atom("c", n as i64 / 2).0 as usize;
    assert_eq!(lean.node_bdd[middle], circuit::bdd::FALSE);
    assert_ne!(full.node_bdd[middle], circuit::bdd::FALSE);
    // The target itself is kept, and is the same function (a conjunction of n variables).
    let target = atom("c", n as i64).0 as usize;
    assert_eq!(
        lean.bdd.size(&[lean.node_bdd[target]]),
        full.bdd.size(&[full.node_bdd[target]])
    );
    assert_eq!(lean.bdd.size(&[lean.queries[0]]), n);
}
