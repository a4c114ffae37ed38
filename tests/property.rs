//! Property test: on random small programs (≤ 12 probabilistic facts plus an annotated
//! disjunction, rules with negation and positive cycles, optional evidence), the circuit's
//! probabilities equal brute-force enumeration of all possible worlds. A second generator puts
//! all six atoms in one stratum (positive recursion only): large cyclic components, both the
//! linear ones (solved by elimination) and those where a body joins two members (iterated).

use proptest::prelude::*;
use std::path::Path;
use tablog::session::{RunOptions, Session};

const STRATA: [&[usize]; 3] = [&[0, 1], &[2, 3], &[4, 5]];
const ONE_STRATUM: [&[usize]; 1] = [&[0, 1, 2, 3, 4, 5]];

fn stratum(atom: usize, one: bool) -> usize {
    if one {
        0
    } else {
        atom / 2
    }
}

#[derive(Clone, Debug)]
enum Literal {
    Fact(usize, bool),
    Ad(usize),
    Atom(usize, bool),
}

#[derive(Clone, Debug)]
struct Program {
    facts: Vec<u32>,
    ad: (u32, u32),
    rules: Vec<(usize, Vec<Literal>)>,
    evidence: Option<(usize, bool)>,
    /// All atoms in one stratum (no negated atoms).
    one_stratum: bool,
}

fn literal(head: usize, nfacts: usize, one: bool) -> impl Strategy<Value = Literal> {
    let s = stratum(head, one);
    let positive_atoms: Vec<usize> = (0..6).filter(|&a| stratum(a, one) <= s).collect();
    let negative_atoms: Vec<usize> = (0..6).filter(|&a| stratum(a, one) < s).collect();
    let mut options: Vec<BoxedStrategy<Literal>> = vec![
        (0..nfacts, any::<bool>()).prop_map(|(f, pos)| Literal::Fact(f, pos)).boxed(),
        (0..2usize).prop_map(Literal::Ad).boxed(),
        proptest::sample::select(positive_atoms).prop_map(|a| Literal::Atom(a, true)).boxed(),
    ];
    if !negative_atoms.is_empty() {
        options.push(proptest::sample::select(negative_atoms).prop_map(|a| Literal::Atom(a, false)).boxed());
    }
    proptest::strategy::Union::new(options)
}

fn program(one: bool) -> impl Strategy<Value = Program> {
    (1usize..=10).prop_flat_map(move |nfacts| {
        let facts = proptest::collection::vec(1u32..=9, nfacts);
        let ad = (1u32..=5, 1u32..=4);
        let rules = proptest::collection::vec(
            (0usize..6).prop_flat_map(move |h| (Just(h), proptest::collection::vec(literal(h, nfacts, one), 1..=3))),
            1..=if one { 14 } else { 9 },
        );
        let evidence = proptest::option::of((0usize..6, any::<bool>()));
        (facts, ad, rules, evidence).prop_map(move |(facts, ad, rules, evidence)| Program { facts, ad, rules, evidence, one_stratum: one })
    })
}

fn source(p: &Program) -> String {
    let mut s = String::new();
    for (i, w) in p.facts.iter().enumerate() {
        s.push_str(&format!("0.{w}::f{i}.\n"));
    }
    s.push_str(&format!("0.{}::x0; 0.{}::x1.\n", p.ad.0, p.ad.1));
    for (h, body) in &p.rules {
        let lits: Vec<String> = body
            .iter()
            .map(|l| match l {
                Literal::Fact(f, true) => format!("f{f}"),
                Literal::Fact(f, false) => format!("\\+f{f}"),
                Literal::Ad(x) => format!("x{x}"),
                Literal::Atom(a, true) => format!("a{a}"),
                Literal::Atom(a, false) => format!("\\+a{a}"),
            })
            .collect();
        s.push_str(&format!("a{h} :- {}.\n", lits.join(", ")));
    }
    // Every atom has at least a failing definition, so that none is unknown.
    for a in 0..6 {
        s.push_str(&format!("a{a} :- fail.\n"));
    }
    if let Some((a, v)) = p.evidence {
        s.push_str(&format!("evidence(a{a}, {v}).\n"));
    }
    for a in 0..6 {
        s.push_str(&format!("query(a{a}).\n"));
    }
    s
}

/// Exact marginals by enumerating every world; `None` if the evidence has probability 0.
fn brute_force(p: &Program) -> Option<Vec<f64>> {
    let n = p.facts.len();
    let (pa, pb) = (p.ad.0 as f64 / 10.0, p.ad.1 as f64 / 10.0);
    let mut totals = [0.0; 6];
    let mut z = 0.0;
    for mask in 0u32..(1 << n) {
        for ad in 0..3 {
            let mut w: f64 = (0..n)
                .map(|i| {
                    let q = p.facts[i] as f64 / 10.0;
                    if mask >> i & 1 == 1 {
                        q
                    } else {
                        1.0 - q
                    }
                })
                .product();
            w *= [pa, pb, 1.0 - pa - pb][ad];
            let mut truth = [false; 6];
            let strata: &[&[usize]] = if p.one_stratum { &ONE_STRATUM } else { &STRATA };
            for atoms in strata {
                loop {
                    let mut changed = false;
                    for (h, body) in &p.rules {
                        if !atoms.contains(h) || truth[*h] {
                            continue;
                        }
                        let holds = body.iter().all(|l| match *l {
                            Literal::Fact(f, pos) => (mask >> f & 1 == 1) == pos,
                            Literal::Ad(x) => ad == x,
                            Literal::Atom(a, pos) => truth[a] == pos,
                        });
                        if holds {
                            truth[*h] = true;
                            changed = true;
                        }
                    }
                    if !changed {
                        break;
                    }
                }
            }
            if let Some((a, v)) = p.evidence {
                if truth[a] != v {
                    continue;
                }
            }
            z += w;
            for a in 0..6 {
                if truth[a] {
                    totals[a] += w;
                }
            }
        }
    }
    if z <= 1e-12 {
        return None;
    }
    Some(totals.iter().map(|t| t / z).collect())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]
    #[test]
    fn circuit_equals_enumeration(p in program(false)) {
        check(&p)?;
    }

    #[test]
    fn cyclic_circuit_equals_enumeration(p in program(true)) {
        check(&p)?;
    }
}

fn check(p: &Program) -> Result<(), TestCaseError> {
    let text = source(p);
    let mut session = Session::new();
    session.load_source("random.pl", &text, Path::new(".")).expect("generated programs parse");
    let result = session.probabilities(&RunOptions::default(), None);
    match brute_force(p) {
        None => {
            let diags = result.expect_err("zero-probability evidence must be rejected");
            prop_assert_eq!(diags[0].class.name(), "InconsistentEvidenceError");
        }
        Some(expected) => {
            let answers = result.map_err(|d| TestCaseError::fail(format!("{:?}\n{text}", d[0])))?;
            prop_assert_eq!(answers.results.len(), 6);
            for (i, (name, value)) in answers.results.iter().enumerate() {
                prop_assert_eq!(name, &format!("a{i}"));
                prop_assert!((value - expected[i]).abs() < 1e-9, "a{}: {} vs {}\n{}", i, value, expected[i], text);
            }
        }
    }
    Ok(())
}
