//! Property tests of the optimisers on random small programs, against brute force:
//! - DTProbLog: up to 5 decisions (optionally a decision AD and an `ensure_false` constraint),
//!   up to 5 probabilistic facts, rules with negation and positive cycles, utilities on
//!   atoms, decisions and negated atoms, optional evidence. The exact solver's score equals
//!   the best expected utility over every admissible strategy, computed by enumerating all
//!   strategies and all worlds; its strategy attains it; local search returns an admissible
//!   strategy whose reported score is its true expected utility.
//! - MAP: the joint assignment of the queried facts equals the most probable one given the
//!   evidence, with its conditional probability.

mod common;

use proptest::prelude::*;
use std::path::Path;
use tablog_core::dt::Strategy as DtStrategy;
use tablog_core::session::{DtSearch, MapMode, RunOptions, Session};

const ATOMS: usize = 6;

fn stratum(atom: usize) -> usize {
    atom / 2
}

#[derive(Clone, Debug)]
enum Literal {
    Fact(usize, bool),
    Decision(usize, bool),
    Choice(usize),
    Atom(usize, bool),
}

#[derive(Clone, Debug)]
struct Program {
    facts: Vec<u32>,
    decisions: usize,
    /// A decision AD `?::e0; ?::e1; ?::e2` (exactly one is chosen).
    with_ad: bool,
    rules: Vec<(usize, Vec<Literal>)>,
    /// `(literal, reward)`: atoms (`Atom`), decisions and AD heads.
    utilities: Vec<(Literal, i32)>,
    evidence: Option<(usize, bool)>,
    /// `ensure_false :- d_i, d_j.`
    forbid: Option<(usize, usize)>,
}

fn literal(head: usize, nfacts: usize, ndec: usize) -> impl Strategy<Value = Literal> {
    let options: Vec<BoxedStrategy<Literal>> = vec![
        (0..nfacts, any::<bool>())
            .prop_map(|(f, pos)| Literal::Fact(f, pos))
            .boxed(),
        (0..ndec, any::<bool>())
            .prop_map(|(d, pos)| Literal::Decision(d, pos))
            .boxed(),
        (0..3usize).prop_map(Literal::Choice).boxed(),
    ];
    common::stratified_literal(head, ATOMS, stratum, options, Literal::Atom)
}

fn utility_literal(ndec: usize) -> impl Strategy<Value = Literal> {
    prop_oneof![
        (0..ATOMS, any::<bool>()).prop_map(|(a, pos)| Literal::Atom(a, pos)),
        (0..ndec).prop_map(|d| Literal::Decision(d, true)),
        (0..3usize).prop_map(Literal::Choice),
    ]
}

fn program() -> impl Strategy<Value = Program> {
    (1usize..=5, 1usize..=5, any::<bool>()).prop_flat_map(|(nfacts, ndec, with_ad)| {
        let facts = proptest::collection::vec(1u32..=9, nfacts);
        let rules = proptest::collection::vec(
            (0usize..ATOMS).prop_flat_map(move |h| {
                (
                    Just(h),
                    proptest::collection::vec(literal(h, nfacts, ndec), 1..=3),
                )
            }),
            1..=8,
        );
        let utilities = proptest::collection::vec((utility_literal(ndec), -6i32..=10), 1..=5);
        let evidence = proptest::option::weighted(0.3, (0usize..ATOMS, any::<bool>()));
        let forbid = proptest::option::weighted(0.3, (0..ndec, 0..ndec));
        (facts, rules, utilities, evidence, forbid).prop_map(
            move |(facts, rules, utilities, evidence, forbid)| Program {
                facts,
                decisions: ndec,
                with_ad,
                rules,
                utilities,
                evidence,
                forbid: forbid.filter(|(i, j)| i != j),
            },
        )
    })
}

fn literal_text(l: &Literal) -> String {
    match l {
        Literal::Fact(f, true) => format!("f{f}"),
        Literal::Fact(f, false) => format!("\\+f{f}"),
        Literal::Decision(d, true) => format!("d{d}"),
        Literal::Decision(d, false) => format!("\\+d{d}"),
        Literal::Choice(x) => format!("e{x}"),
        Literal::Atom(a, true) => format!("a{a}"),
        Literal::Atom(a, false) => format!("\\+a{a}"),
    }
}

fn source(p: &Program) -> String {
    let mut s = String::new();
    for (i, w) in p.facts.iter().enumerate() {
        s.push_str(&format!("0.{w}::f{i}.\n"));
    }
    for d in 0..p.decisions {
        s.push_str(&format!("?::d{d}.\n"));
    }
    if p.with_ad {
        s.push_str("?::e0; ?::e1; ?::e2.\n");
    } else {
        // Without the AD the e atoms are plain probabilistic facts.
        s.push_str("0.3::e0.\n0.5::e1.\n0.6::e2.\n");
    }
    for (h, body) in &p.rules {
        let lits: Vec<String> = body.iter().map(literal_text).collect();
        s.push_str(&format!("a{h} :- {}.\n", lits.join(", ")));
    }
    for a in 0..ATOMS {
        s.push_str(&format!("a{a} :- fail.\n"));
    }
    for (l, r) in &p.utilities {
        s.push_str(&format!("utility({}, {r}).\n", literal_text(l)));
    }
    if let Some((a, v)) = p.evidence {
        s.push_str(&format!("evidence(a{a}, {v}).\n"));
    }
    if let Some((i, j)) = p.forbid {
        s.push_str(&format!("ensure_false :- d{i}, d{j}.\n"));
    }
    s
}

/// One world's truth values of the atoms, given facts, decisions and the AD/e-atoms.
fn derive(p: &Program, facts: u32, decisions: u32, e: [bool; 3]) -> [bool; ATOMS] {
    common::derive(&p.rules, 3, stratum, |l, truth: &[bool; ATOMS]| match *l {
        Literal::Fact(f, pos) => (facts >> f & 1 == 1) == pos,
        Literal::Decision(d, pos) => (decisions >> d & 1 == 1) == pos,
        Literal::Choice(x) => e[x],
        Literal::Atom(a, pos) => truth[a] == pos,
    })
}

/// The expected utility of a strategy (decision bits, and the chosen AD head if any) by
/// enumerating the worlds; `None` when the evidence is impossible or the strategy forbidden.
fn expected_utility(p: &Program, decisions: u32, head: Option<usize>) -> Option<f64> {
    if let Some((i, j)) = p.forbid {
        if decisions >> i & 1 == 1 && decisions >> j & 1 == 1 {
            return None;
        }
    }
    let n = p.facts.len();
    let (mut z, mut total) = (0.0, 0.0);
    let e_worlds: Vec<([bool; 3], f64)> = match head {
        Some(h) => vec![([h == 0, h == 1, h == 2], 1.0)],
        None => (0..8u32)
            .map(|m| {
                let bits = [m & 1 == 1, m & 2 == 2, m & 4 == 4];
                let w = [0.3, 0.5, 0.6]
                    .iter()
                    .zip(bits)
                    .map(|(&q, b)| if b { q } else { 1.0 - q })
                    .product();
                (bits, w)
            })
            .collect(),
    };
    for facts in 0u32..(1 << n) {
        let wf: f64 = (0..n)
            .map(|i| {
                if facts >> i & 1 == 1 {
                    p.facts[i] as f64 / 10.0
                } else {
                    1.0 - p.facts[i] as f64 / 10.0
                }
            })
            .product();
        for &(e, we) in &e_worlds {
            let w = wf * we;
            let truth = derive(p, facts, decisions, e);
            if let Some((a, v)) = p.evidence {
                if truth[a] != v {
                    continue;
                }
            }
            z += w;
            for (l, r) in &utility_table(p) {
                let holds = match *l {
                    Literal::Atom(a, pos) => truth[a] == pos,
                    Literal::Decision(d, _) => decisions >> d & 1 == 1,
                    Literal::Choice(x) => e[x],
                    Literal::Fact(..) => unreachable!("no utilities on facts"),
                };
                if holds {
                    total += w * *r as f64;
                }
            }
        }
    }
    (z > 1e-12).then(|| total / z)
}

/// The utilities as `problog dt` reads them: a dictionary of the distinct `(literal, reward)`
/// solutions, so each literal counts once, with its last distinct reward.
fn utility_table(p: &Program) -> Vec<(Literal, i32)> {
    let mut out: Vec<(Literal, i32)> = Vec::new();
    let mut seen: Vec<(String, i32)> = Vec::new();
    for (l, r) in &p.utilities {
        let text = literal_text(l);
        if seen.contains(&(text.clone(), *r)) {
            continue;
        }
        seen.push((text.clone(), *r));
        match out.iter_mut().find(|(m, _)| literal_text(m) == text) {
            Some(slot) => slot.1 = *r,
            None => out.push((l.clone(), *r)),
        }
    }
    out
}

/// The decisions (`d<i>`, and `e<j>` with the AD) in the order grounding meets them, as
/// `problog dt`'s ground program lists them: the utilities' literals (each once, in order),
/// then the constraint, then the evidence; a rule body left to right, stopping at an atom
/// without derivations. `None` when a positive cycle makes the order depend on when a table's
/// later answers resume its callers.
fn grounding_order(p: &Program) -> Option<Vec<String>> {
    struct Walk<'a> {
        p: &'a Program,
        state: [u8; ATOMS], // 0 new, 1 running, 2 no answer, 3 answers
        order: Vec<String>,
        cyclic: bool,
    }
    impl Walk<'_> {
        fn meet(&mut self, name: String) {
            if !self.order.contains(&name) {
                self.order.push(name);
            }
        }
        /// Whether the literal can hold (a probabilistic one always can).
        fn literal(&mut self, l: &Literal) -> bool {
            match *l {
                Literal::Fact(..) => true,
                Literal::Decision(d, _) => {
                    self.meet(format!("d{d}"));
                    true
                }
                Literal::Choice(x) => {
                    if self.p.with_ad {
                        self.meet(format!("e{x}"));
                    }
                    true
                }
                // Below a negation an atom is never certain here, so `\+ a` can hold.
                Literal::Atom(a, pos) => self.atom(a) || !pos,
            }
        }
        fn atom(&mut self, a: usize) -> bool {
            match self.state[a] {
                1 => {
                    self.cyclic = true;
                    return false;
                }
                0 => {}
                s => return s == 3,
            }
            self.state[a] = 1;
            let mut found = false;
            for (h, body) in &self.p.rules {
                if *h == a && body.iter().all(|l| self.literal(l)) {
                    found = true;
                }
            }
            self.state[a] = if found { 3 } else { 2 };
            found
        }
    }
    let mut walk = Walk {
        p,
        state: [0; ATOMS],
        order: Vec::new(),
        cyclic: false,
    };
    for (l, _) in utility_table(p) {
        walk.literal(&l);
    }
    if let Some((i, j)) = p.forbid {
        walk.meet(format!("d{i}"));
        walk.meet(format!("d{j}"));
    }
    if let Some((a, _)) = p.evidence {
        walk.atom(a);
    }
    (!walk.cyclic).then_some(walk.order)
}

/// Every admissible strategy's expected utility.
fn all_strategies(p: &Program) -> Vec<(u32, Option<usize>, f64)> {
    let heads: Vec<Option<usize>> = if p.with_ad {
        vec![Some(0), Some(1), Some(2)]
    } else {
        vec![None]
    };
    let heads = if p.with_ad && !mentions(p).iter().any(|&m| m) {
        vec![Some(0)]
    } else {
        heads
    };
    let mut out = Vec::new();
    for d in 0u32..(1 << p.decisions) {
        for &h in &heads {
            if let Some(eu) = expected_utility(p, d, h) {
                out.push((d, h, eu));
            }
        }
    }
    out
}

/// Which of the e atoms the rules or utilities use (only those are ground decisions).
fn mentions(p: &Program) -> [bool; 3] {
    let mut used = [false; 3];
    for l in p
        .rules
        .iter()
        .flat_map(|(_, b)| b.iter())
        .chain(p.utilities.iter().map(|(l, _)| l))
    {
        if let Literal::Choice(x) = l {
            used[*x] = true;
        }
    }
    used
}

/// The decision bits and AD head of a returned strategy.
fn read_strategy(p: &Program, s: &DtStrategy) -> (u32, Option<usize>) {
    let value = |name: &str| {
        s.choices
            .iter()
            .find(|c| c.term.as_atom() == Some(name))
            .is_some_and(|c| c.value)
    };
    let bits = (0..p.decisions)
        .filter(|d| value(&format!("d{d}")))
        .fold(0, |acc, d| acc | 1 << d);
    let head = p.with_ad.then(|| {
        (0..3)
            .find(|&h| value(&format!("e{h}")))
            .unwrap_or(usize::MAX)
    });
    (bits, head)
}

fn solve(text: &str, search: DtSearch) -> Result<DtStrategy, String> {
    let mut session = Session::new();
    session
        .load_source("random.pl", text, Path::new("."))
        .expect("generated programs parse");
    session
        .decide(&RunOptions::default(), search)
        .map(|(s, _)| s)
        .map_err(|d| format!("{:?}", d[0]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]
    #[test]
    fn exact_dt_equals_enumeration(p in program()) {
        let text = source(&p);
        let strategies = all_strategies(&p);
        let exact = solve(&text, DtSearch::Exact);
        if strategies.is_empty() {
            prop_assert!(exact.is_err(), "no admissible strategy must be an error\n{}", text);
            return Ok(());
        }
        let best = strategies.iter().map(|s| s.2).fold(f64::NEG_INFINITY, f64::max);
        let found = exact.map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        prop_assert!((found.score - best).abs() < 1e-9, "score {} vs best {}\n{}", found.score, best, text);
        let (bits, head) = read_strategy(&p, &found);
        let eu = expected_utility(&p, bits, head);
        prop_assert!(eu.is_some_and(|eu| (eu - best).abs() < 1e-9), "returned strategy has EU {:?}, best {}\n{}", eu, best, text);
        // Among the optimal strategies, the first in ProbLog's order of the decisions (the
        // order grounding meets them), 0 before 1. The key lists the values of the ground
        // decisions (those the strategy reports).
        if let Some(order) = grounding_order(&p) {
            let reported = |name: &String| found.choices.iter().any(|c| c.term.as_atom() == Some(name.as_str()));
            for c in &found.choices {
                let name = c.term.to_string();
                prop_assert!(order.contains(&name), "decision {} not met by the model walk\n{}", name, text);
            }
            let order_key = |d: u32, h: Option<usize>| -> Vec<bool> {
                order.iter().filter(|n| reported(n)).map(|n| {
                    let i: u32 = n[1..].parse().expect("d<i> or e<j>");
                    if n.starts_with('d') { d >> i & 1 == 1 } else { h == Some(i as usize) }
                }).collect()
            };
            let first = strategies.iter().filter(|s| (s.2 - best).abs() < 1e-10).map(|s| order_key(s.0, s.1)).min().expect("an optimum");
            prop_assert_eq!(order_key(bits, head), first, "tie-break\n{}", text);
        }

        // Local search may miss every admissible strategy (it then says so); when it returns
        // one, its score is that strategy's true expected utility.
        let Ok(local) = solve(&text, DtSearch::Local) else { return Ok(()) };
        let (bits, head) = read_strategy(&p, &local);
        let eu = expected_utility(&p, bits, head);
        prop_assert!(eu.is_some_and(|eu| (eu - local.score).abs() < 1e-9 && eu <= best + 1e-9), "local search: EU {:?}, reported {}\n{}", eu, local.score, text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]
    /// An exact search cut after a few nodes (as the time budget cuts it) returns a strategy
    /// whose score is its true expected utility, at most the optimum, and an upper bound at
    /// least the optimum.
    #[test]
    fn cut_dt_search_brackets_the_optimum(p in program(), visits in 0u64..6) {
        let text = source(&p);
        let strategies = all_strategies(&p);
        if strategies.is_empty() {
            return Ok(());
        }
        let best = strategies.iter().map(|s| s.2).fold(f64::NEG_INFINITY, f64::max);
        let mut session = Session::new();
        session.load_source("random.pl", &text, Path::new(".")).expect("parses");
        let (gp, circuit, _) = session
            .decision_circuit(&RunOptions::default())
            .map_err(|d| TestCaseError::fail(format!("{:?}\n{text}", d[0])))?;
        let limits = tablog_core::dt::SearchLimits { max_visits: Some(visits), ..Default::default() };
        let Ok(found) = session.solve_decisions(&gp, &circuit, DtSearch::Exact, &limits) else {
            // Cut before local search found any admissible strategy.
            return Ok(());
        };
        let (bits, head) = read_strategy(&p, &found);
        let eu = expected_utility(&p, bits, head);
        prop_assert!(eu.is_some_and(|eu| (eu - found.score).abs() < 1e-9), "EU {:?}, reported {}\n{}", eu, found.score, text);
        prop_assert!(found.score <= best + 1e-9, "score {} above the optimum {}\n{}", found.score, best, text);
        match found.upper_bound {
            Some(upper) => prop_assert!(upper >= best - 1e-9, "bound {} below the optimum {}\n{}", upper, best, text),
            None => prop_assert!((found.score - best).abs() < 1e-9, "uncut but not optimal\n{}", text),
        }
    }
}

/// A MAP problem: facts, rules over them, evidence on one atom, queries on some facts.
#[derive(Clone, Debug)]
struct MapProblem {
    facts: Vec<u32>,
    rules: Vec<(usize, Vec<(usize, bool)>)>,
    evidence: (usize, bool),
    queried: Vec<bool>,
}

fn map_problem() -> impl Strategy<Value = MapProblem> {
    (2usize..=6).prop_flat_map(|n| {
        (
            proptest::collection::vec(1u32..=9, n),
            proptest::collection::vec(
                (
                    0usize..2,
                    proptest::collection::vec((0..n, any::<bool>()), 1..=3),
                ),
                1..=5,
            ),
            (0usize..2, any::<bool>()),
            proptest::collection::vec(any::<bool>(), n),
        )
            .prop_map(|(facts, rules, evidence, queried)| MapProblem {
                facts,
                rules,
                evidence,
                queried,
            })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn joint_map_equals_enumeration(p in map_problem()) {
        let n = p.facts.len();
        let mut text = String::new();
        for (i, w) in p.facts.iter().enumerate() {
            text.push_str(&format!("0.{w}::f{i}.\n"));
        }
        for (h, body) in &p.rules {
            let lits: Vec<String> = body.iter().map(|&(f, pos)| if pos { format!("f{f}") } else { format!("\\+f{f}") }).collect();
            text.push_str(&format!("b{h} :- {}.\n", lits.join(", ")));
        }
        text.push_str("b0 :- fail.\nb1 :- fail.\n");
        text.push_str(&format!("evidence(b{}, {}).\n", p.evidence.0, p.evidence.1));
        for i in (0..n).filter(|&i| p.queried[i]) {
            text.push_str(&format!("query(f{i}).\n"));
        }
        // Brute force: the joint probability of each assignment of the queried facts with e.
        let mut joint = std::collections::BTreeMap::<u32, f64>::new();
        let mut z = 0.0;
        for world in 0u32..(1 << n) {
            let w: f64 = (0..n).map(|i| if world >> i & 1 == 1 { p.facts[i] as f64 / 10.0 } else { 1.0 - p.facts[i] as f64 / 10.0 }).product();
            let holds = |h: usize| p.rules.iter().any(|(head, body)| *head == h && body.iter().all(|&(f, pos)| (world >> f & 1 == 1) == pos));
            if holds(p.evidence.0) != p.evidence.1 {
                continue;
            }
            z += w;
            let key = (0..n).filter(|&i| p.queried[i] && world >> i & 1 == 1).fold(0, |acc, i| acc | 1 << i);
            *joint.entry(key).or_default() += w;
        }
        let mut session = Session::new();
        session.load_source("map.pl", &text, Path::new(".")).expect("parses");
        let result = session.map(&RunOptions::default(), MapMode::Joint);
        if z <= 1e-12 {
            prop_assert!(result.is_err(), "impossible evidence must be an error\n{}", text);
            return Ok(());
        }
        let best = joint.values().fold(0.0f64, |a, &b| a.max(b)) / z;
        let (s, _) = result.map_err(|d| TestCaseError::fail(format!("{:?}\n{text}", d[0])))?;
        prop_assert!((s.score - best).abs() < 1e-9, "score {} vs {}\n{}", s.score, best, text);
        let key = s.choices.iter().filter(|c| c.value).map(|c| c.term.as_atom().expect("f<i>")[1..].parse::<u32>().expect("f<i>")).fold(0, |acc, i| acc | 1 << i);
        let p_key = joint.get(&key).copied().unwrap_or(0.0) / z;
        prop_assert!((p_key - best).abs() < 1e-9, "returned assignment has probability {} vs {}\n{}", p_key, best, text);
    }
}
