//! Window bounds (`tablog prob --bounds` on acyclic programs): on random grid-shaped Bayesian
//! networks small enough to answer exactly, the bounds from the queries' nearest ancestors
//! alone (no split of the worlds) contain the exact answers wherever the evidence sits; and on
//! a grid too wide for a BDD they are narrow and contain the answer of variable elimination.

use proptest::prelude::*;
use std::fmt::Write;
use std::path::Path;
use tablog_core::bounds::BoundsOptions;
use tablog_core::session::{RunOptions, Session};

/// A w×h grid network in the form of `../shared/bench/gen.py`'s `bn` family: node (i, j) has
/// parents (i−1, j) and (i, j−1), one rule per parent configuration; `cpt` gives each rule's
/// probability in turn (cycled).
fn grid(
    w: usize,
    h: usize,
    cpt: &[u32],
    evidence: &[(usize, usize, bool)],
    queries: &[(usize, usize)],
) -> String {
    let mut next = cpt.iter().cycle().map(|&p| f64::from(p) / 100.0);
    let mut p = String::new();
    for i in 0..h {
        for j in 0..w {
            let parents: Vec<String> = [
                (i > 0).then(|| format!("x({},{j})", i - 1)),
                (j > 0).then(|| format!("x({i},{})", j - 1)),
            ]
            .into_iter()
            .flatten()
            .collect();
            for config in 0..1usize << parents.len() {
                let body: Vec<String> = parents
                    .iter()
                    .enumerate()
                    .map(|(k, a)| {
                        if config >> k & 1 == 0 {
                            a.clone()
                        } else {
                            format!("\\+{a}")
                        }
                    })
                    .collect();
                let prob = next.next().unwrap_or(0.5);
                if body.is_empty() {
                    let _ = writeln!(p, "{prob}::x({i},{j}).");
                } else {
                    let _ = writeln!(p, "{prob}::x({i},{j}) :- {}.", body.join(", "));
                }
            }
        }
    }
    for (i, j, v) in evidence {
        let _ = writeln!(p, "evidence(x({i},{j}), {v}).");
    }
    for (i, j) in queries {
        let _ = writeln!(p, "query(x({i},{j})).");
    }
    p
}

fn exact(text: &str) -> Vec<f64> {
    let mut session = Session::new();
    session
        .load_source("grid.pl", text, Path::new("."))
        .expect("grids parse");
    let answers = session
        .probabilities(&RunOptions::default())
        .expect("small grids are exact");
    answers.results.iter().map(|a| a.probability).collect()
}

/// The bounds before any split of the worlds: the windows' alone where they apply, grown
/// until they are `gap` wide (or the windows' budget ends).
fn unsplit_bounds(text: &str, gap: f64) -> Vec<(f64, f64)> {
    let mut session = Session::new();
    session
        .load_source("grid.pl", text, Path::new("."))
        .expect("grids parse");
    let search = BoundsOptions {
        max_expansions: 0,
        gap,
        ..BoundsOptions::default()
    };
    let (bounds, _) = session
        .bounds(&RunOptions::default(), &search)
        .expect("bounds");
    bounds.results.iter().map(|b| (b.lower, b.upper)).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn window_bounds_contain_the_exact_answers(
        w in 2usize..6,
        h in 2usize..6,
        cpt in proptest::collection::vec(1u32..100, 8..40),
        evidence in proptest::collection::vec((0usize..6, 0usize..6, any::<bool>()), 0..3),
        queries in proptest::collection::vec((0usize..6, 0usize..6), 1..4),
    ) {
        let evidence: Vec<_> = evidence.into_iter().filter(|&(i, j, _)| i < h && j < w).collect();
        let mut queries: Vec<_> = queries.into_iter().map(|(i, j)| (i % h, j % w)).collect();
        queries.sort();
        queries.dedup();
        let text = grid(w, h, &cpt, &evidence, &queries);
        let mut session = Session::new();
        session.load_source("grid.pl", &text, Path::new(".")).expect("grids parse");
        // Impossible evidence (a CPT of 0 or 1 is not generated, but rounding is): skip.
        let Ok(answers) = session.probabilities(&RunOptions::default()) else {
            return Ok(());
        };
        let expected: Vec<f64> = answers.results.iter().map(|a| a.probability).collect();
        let bounds = unsplit_bounds(&text, 1e-9);
        prop_assert_eq!(bounds.len(), expected.len());
        for ((lo, hi), x) in bounds.iter().zip(&expected) {
            prop_assert!(*lo <= x + 1e-9 && *x <= hi + 1e-9, "[{}, {}] misses {}\n{}", lo, hi, x, text);
        }
    }
}

/// A 16×16 grid with evidence on two far corners (the `bn` benchmark's shape): the window
/// bounds of the two queries are within 0.01 before any split and contain the answers of
/// variable elimination on the same program.
#[test]
fn a_wide_grid_gets_narrow_window_bounds() {
    let cpt: Vec<u32> = (0..97u32).map(|k| 1 + (k * 37 + 11) % 98).collect();
    let text = grid(
        16,
        16,
        &cpt,
        &[(0, 15, true), (15, 0, false)],
        &[(15, 15), (8, 8)],
    );
    assert_narrow_and_sound(&text);
}

/// Evidence next to the query (its parent, and the atom two steps to its left, whose value the
/// grounder puts into the rules that read it, so that it now depends on the query's window
/// instead of being in it), with more far upstream: the bounds are on
/// the ratio `P(q ∧ e_W | b) / P(e_W | b)` and still narrow. (A query upstream of evidence
/// has no window in a grid: everything between them joins it.)
#[test]
fn evidence_inside_the_window_still_gives_narrow_bounds() {
    let cpt: Vec<u32> = (0..89u32).map(|k| 1 + (k * 53 + 7) % 98).collect();
    let evidence = [
        (14, 15, true),
        (15, 13, false),
        (9, 8, true),
        (0, 15, false),
    ];
    let text = grid(16, 16, &cpt, &evidence, &[(15, 15)]);
    assert_narrow_and_sound(&text);
}

/// Every query's window bounds (no split of the worlds) contain the exact answer and are
/// narrower than 0.01.
fn assert_narrow_and_sound(text: &str) {
    let expected = exact(text);
    let bounds = unsplit_bounds(text, 1e-3);
    assert_eq!(bounds.len(), expected.len());
    for ((lo, hi), x) in bounds.iter().zip(&expected) {
        assert!(
            *lo <= x + 1e-9 && *x <= hi + 1e-9,
            "[{lo}, {hi}] misses {x}"
        );
        assert!(hi - lo < 0.01, "[{lo}, {hi}] is not narrow");
    }
}
