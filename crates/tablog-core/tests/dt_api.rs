//! The library API a planner uses: load a decision model once, add the perceived state as
//! facts, get the best strategy and the expected utility of any strategy.

use std::path::Path;
use tablog_core::session::{DtSearch, RunOptions, Session};
use tablog_core::{Literal, Term};

const MODEL: &str = "
% The state arrives as facts: rain/0 and wind/0 may have none.
:- dynamic rain/0.
:- dynamic wind/0.
?::take(umbrella).
?::take(coat).
dry :- \\+rain.
dry :- rain, take(umbrella), \\+wind.
dry :- rain, take(coat).
utility(dry, 60).
utility(take(umbrella), -2).
utility(take(coat), -20).
";

/// The decision `take(what)` with its value.
fn take(what: &str, value: bool) -> Literal {
    Literal::new(Term::compound("take", vec![Term::atom(what)]), value)
}

fn model() -> Session {
    let mut s = Session::new();
    s.load_source("model.pl", MODEL, Path::new("."))
        .expect("model loads");
    s
}

#[test]
fn state_facts_change_the_plan_without_changing_the_model() {
    let base = model();
    let options = RunOptions::default();
    // A calm rainy day: the umbrella is enough.
    let mut calm = base
        .with_facts("<state 1>", "rain.\n")
        .expect("state loads");
    let (best, _) = calm.decide(&options, DtSearch::Exact).expect("solves");
    assert_eq!(best.choices, [take("coat", false), take("umbrella", true)]);
    assert!((best.score - 58.0).abs() < 1e-12);
    // Rain and wind: only the coat keeps one dry.
    let mut windy = base
        .with_facts("<state 2>", "rain.\nwind.\n")
        .expect("state loads");
    let (best, _) = windy.decide(&options, DtSearch::Exact).expect("solves");
    assert_eq!(best.choices, [take("coat", true), take("umbrella", false)]);
    assert!((best.score - 40.0).abs() < 1e-12);
    // The expected utility of a given strategy; the base model is untouched (no rain: dry).
    let eu = windy
        .expected_utility(&options, &[take("umbrella", true)])
        .expect("evaluates");
    assert_eq!(eu, Some(-2.0));
    let mut base = base;
    let eu = base.expected_utility(&options, &[]).expect("evaluates");
    assert_eq!(eu, Some(60.0));
}

#[test]
fn unknown_decisions_are_reported() {
    let mut s = model();
    let err = s
        .expected_utility(&RunOptions::default(), &[take("hat", true)])
        .expect_err("no such decision");
    assert!(err[0].message.contains("take(hat)"), "{}", err[0].message);
}

/// Three steps, one decision AD of ten moves each, a slip per step: the strategy needs a move
/// of 7 (no change either way) twice and then 2 or 4 (the goal in one slip outcome of two).
/// Each head of a decision AD is compiled as "this head and no earlier one", so the circuit
/// only spells out one move per step; with the heads as independent variables it must also
/// represent every step doing several moves at once.
#[test]
fn decision_ads_compile_to_one_move_per_step() {
    let mut program = String::new();
    for step in 1..=3 {
        let heads: Vec<String> = (1..=10).map(|i| format!("?::mv({step},{i})")).collect();
        program.push_str(&format!("{}.\n", heads.join("; ")));
    }
    program.push_str(
        "0.5::slip(C) :- between(1, 3, C).\n\
         pos(0, 0).\n\
         pos(C, V) :- between(1, 3, C), P is C - 1, pos(P, U), mv(C, I), \\+ slip(C), V is (U + I) mod 7.\n\
         pos(C, V) :- between(1, 3, C), P is C - 1, pos(P, U), mv(C, I), slip(C), V is (U + 2 * I) mod 7.\n\
         goal :- pos(3, 4).\n\
         utility(goal, 10).\n",
    );
    let mut s = Session::new();
    s.load_source("chain.pl", &program, Path::new("."))
        .expect("loads");
    let (best, _) = s
        .decide(&RunOptions::default(), DtSearch::Exact)
        .expect("solves");
    assert!((best.score - 5.0).abs() < 1e-12, "{}", best.score);
    let chosen: Vec<String> = best
        .choices
        .iter()
        .filter(|c| c.value)
        .map(|c| c.term.to_string())
        .collect();
    assert_eq!(chosen.len(), 3, "{chosen:?}");
    assert!(best.circuit_nodes < 400, "{} nodes", best.circuit_nodes);
}
