//! The library API a planner uses: load a decision model once, add the perceived state as
//! facts, get the best strategy and the expected utility of any strategy.

use std::path::Path;
use tablog::session::{DtSearch, RunOptions, Session};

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

fn model() -> Session {
    let mut s = Session::new();
    s.load_source("model.pl", MODEL, Path::new(".")).expect("model loads");
    s
}

#[test]
fn state_facts_change_the_plan_without_changing_the_model() {
    let base = model();
    let options = RunOptions::default();
    // A calm rainy day: the umbrella is enough.
    let mut calm = base.with_facts("<state 1>", "rain.\n").expect("state loads");
    let (best, _) = calm.decide(&options, DtSearch::Exact, None).expect("solves");
    assert_eq!(best.choices, vec![("take(coat)".to_string(), false), ("take(umbrella)".to_string(), true)]);
    assert!((best.score - 58.0).abs() < 1e-12);
    // Rain and wind: only the coat keeps one dry.
    let mut windy = base.with_facts("<state 2>", "rain.\nwind.\n").expect("state loads");
    let (best, _) = windy.decide(&options, DtSearch::Exact, None).expect("solves");
    assert_eq!(best.choices, vec![("take(coat)".to_string(), true), ("take(umbrella)".to_string(), false)]);
    assert!((best.score - 40.0).abs() < 1e-12);
    // The expected utility of a given strategy; the base model is untouched (no rain: dry).
    let eu = windy.expected_utility(&options, &[("take(umbrella)".into(), true)]).expect("evaluates");
    assert_eq!(eu, Some(-2.0));
    let mut base = base;
    let eu = base.expected_utility(&options, &[]).expect("evaluates");
    assert_eq!(eu, Some(60.0));
}

#[test]
fn unknown_decisions_are_reported() {
    let mut s = model();
    let err = s.expected_utility(&RunOptions::default(), &[("take(hat)".into(), true)]).expect_err("no such decision");
    assert!(err[0].message.contains("take(hat)"), "{}", err[0].message);
}
