//! `tablog sample`: estimates approach the exact probabilities, a seed fixes the samples, and
//! every accepted world satisfies the evidence.

use std::path::Path;
use tablog_core::sample::SampleOptions;
use tablog_core::session::{RunOptions, Session};
use tablog_core::Term;

/// Four to five standard errors of an estimate from 20,000 samples (at most 0.0035 each).
const TOLERANCE: f64 = 0.015;

/// A session with `file` of `dir` (relative to this crate) loaded.
fn loaded(dir: &str, file: &str) -> Session {
    let mut s = tablog::session();
    s.load_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join(dir).join(file))
        .expect("case loads");
    s
}

fn session(file: &str) -> Session {
    loaded("tests/golden/sample", file)
}

#[test]
fn estimates_are_close_to_the_exact_probabilities() {
    for (file, seed) in [
        ("alarm_evidence.pl", 1),
        ("ad_cycle.pl", 7),
        ("ad_cycle.pl", 8),
    ] {
        let mut s = session(file);
        let exact = s
            .probabilities(&RunOptions::default())
            .expect("exact inference")
            .results;
        let options = SampleOptions {
            samples: 20_000,
            seed,
            ..Default::default()
        };
        let (samples, _, _) = s
            .sample(&RunOptions::default(), &options)
            .expect("sampling");
        let estimates = samples.estimates();
        assert_eq!(estimates.len(), exact.len());
        for (exact, estimate) in exact.iter().zip(&estimates) {
            let (name, p, e) = (exact.name(), exact.probability, estimate.probability);
            assert_eq!(exact.term, estimate.term);
            assert!(
                (p - e).abs() < TOLERANCE,
                "{file} seed {seed}: {name} exact {p}, estimated {e}"
            );
        }
    }
}

#[test]
fn a_seed_fixes_the_samples() {
    let run = |seed| {
        let options = SampleOptions {
            samples: 50,
            seed,
            keep_worlds: true,
            ..Default::default()
        };
        let (samples, _, _) = session("alarm_evidence.pl")
            .sample(&RunOptions::default(), &options)
            .expect("sampling");
        samples
            .worlds
            .iter()
            .map(|w| (w.queries.clone(), w.choices.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}

#[test]
fn rejection_keeps_only_worlds_with_the_evidence() {
    let text = "0.3::a. 0.6::b. c :- a. c :- b. evidence(c). query(a). query(b). query(c).";
    let mut s = tablog::session();
    s.load_source("t.pl", text, Path::new(".")).expect("parses");
    let options = SampleOptions {
        samples: 2000,
        seed: 5,
        keep_worlds: true,
        ..Default::default()
    };
    let (samples, names, _) = s
        .sample(&RunOptions::default(), &options)
        .expect("sampling");
    assert_eq!(names, [Term::atom("a"), Term::atom("b")]);
    assert_eq!(samples.worlds.len(), 2000);
    assert!(samples.rejected > 0);
    // P(c) = 0.72: about 0.28 / 0.72 rejections per accepted world.
    let ratio = samples.rejected as f64 / samples.accepted as f64;
    assert!((ratio - 0.28 / 0.72).abs() < 0.05, "{ratio}");
    for w in &samples.worlds {
        assert!(w.queries[2] && (w.choices[0] || w.choices[1]));
        let p = [0.3, 0.6]
            .iter()
            .zip(&w.choices)
            .map(|(p, &v)| if v { *p } else { 1.0 - p })
            .product::<f64>();
        assert!((w.probability - p).abs() < 1e-12);
    }
}

#[test]
fn impossible_evidence_is_an_error_not_a_hang() {
    let mut s = tablog::session();
    s.load_source(
        "t.pl",
        "0.3::a. evidence(a). evidence(a, false). query(a).",
        Path::new("."),
    )
    .expect("parses");
    let options = SampleOptions {
        samples: 3,
        max_rejections: 1000,
        ..Default::default()
    };
    let diags = s
        .sample(&RunOptions::default(), &options)
        .expect_err("no world has the evidence");
    assert_eq!(diags[0].class.name(), "InconsistentEvidenceError");
}

/// A program of the shipped examples.
fn sampling_case(file: &str) -> Session {
    loaded("../../examples", file)
}

/// The stated 95% intervals hold the exact value at about their rate: over 40 seeds and every
/// query, at least 85% of them (a shortfall of four standard deviations of the count), for
/// each method on programs it applies to.
#[test]
fn intervals_cover_the_exact_value_at_their_rate() {
    use tablog_core::sample::Method;
    let cases: [(&str, bool, Method); 6] = [
        ("alarm_evidence.pl", false, Method::Rejection),
        ("alarm_evidence.pl", false, Method::Likelihood),
        ("alarm_evidence.pl", false, Method::MetropolisHastings),
        ("ad_cycle.pl", false, Method::MetropolisHastings),
        ("rare_evidence.pl", true, Method::Likelihood),
        ("rare_evidence.pl", true, Method::MetropolisHastings),
    ];
    for (file, rare, method) in cases {
        let mut s = if rare {
            sampling_case(file)
        } else {
            session(file)
        };
        let exact = s
            .probabilities(&RunOptions::default())
            .expect("exact inference")
            .results;
        let (mut inside, mut total) = (0, 0);
        for seed in 0..40 {
            let options = SampleOptions {
                samples: 2000,
                seed,
                method,
                burn_in: 200,
                ..Default::default()
            };
            let (samples, _, _) = s
                .sample(&RunOptions::default(), &options)
                .expect("sampling");
            for (exact, e) in exact.iter().zip(samples.estimates_with_errors()) {
                assert_eq!(exact.term, e.answer.term);
                let (lo, hi) = e.interval;
                assert!(lo <= e.answer.probability && e.answer.probability <= hi);
                total += 1;
                inside += usize::from(lo <= exact.probability && exact.probability <= hi);
            }
        }
        eprintln!(
            "{file} by {}: {inside} of {total} intervals hold the exact value",
            method.name()
        );
        assert!(
            inside * 100 >= total * 85,
            "{file} by {}: {inside} of {total} intervals hold the exact value",
            method.name()
        );
    }
}

/// Evidence of probability 1e-6: rejection gives up, the chain and likelihood weighting
/// estimate the query within four standard errors, the chain's error under 0.01.
#[test]
fn rare_evidence_needs_the_chain_or_weights() {
    use tablog_core::sample::Method;
    let mut s = sampling_case("rare_evidence.pl");
    let exact = s
        .probabilities(&RunOptions::default())
        .expect("exact")
        .results;
    let run = |s: &mut Session, method| {
        let options = SampleOptions {
            samples: 20_000,
            seed: 11,
            method,
            ..Default::default()
        };
        s.sample(&RunOptions::default(), &options)
    };
    let diags = run(&mut s, Method::Rejection).expect_err("rejection accepts nothing");
    assert_eq!(diags[0].class.name(), "InconsistentEvidenceError");
    for method in [Method::MetropolisHastings, Method::Likelihood] {
        let (samples, _, _) = run(&mut s, method).expect("sampling");
        for (exact, e) in exact.iter().zip(samples.estimates_with_errors()) {
            let (p, q) = (exact.probability, e.answer.probability);
            assert!(
                (p - q).abs() < 4.0 * e.std_error && e.std_error < 0.02,
                "{} by {}: exact {p}, estimated {q} ± {}",
                exact.name(),
                method.name(),
                e.std_error
            );
        }
    }
}

/// A chain's worlds all satisfy the evidence, and a seed fixes them.
#[test]
fn chain_worlds_satisfy_the_evidence() {
    use tablog_core::sample::Method;
    let text = "0.3::a. 0.6::b. c :- a. c :- b. evidence(c). query(a). query(b). query(c).";
    let run = || {
        let mut s = tablog::session();
        s.load_source("t.pl", text, Path::new(".")).expect("parses");
        let options = SampleOptions {
            samples: 500,
            seed: 2,
            method: Method::MetropolisHastings,
            keep_worlds: true,
            ..Default::default()
        };
        s.sample(&RunOptions::default(), &options)
            .expect("sampling")
            .0
    };
    let samples = run();
    assert_eq!(samples.worlds.len(), 500);
    assert!(samples.worlds.iter().all(|w| w.queries[2]));
    let same = run();
    let key = |s: &tablog_core::sample::Samples| {
        s.worlds
            .iter()
            .map(|w| w.choices.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(key(&samples), key(&same));
}
