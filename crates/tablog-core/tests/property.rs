//! Property test: on random small programs (≤ 12 probabilistic facts plus an annotated
//! disjunction, rules with negation and positive cycles, optional evidence), the circuit's
//! probabilities equal brute-force enumeration of all possible worlds, and so does the most
//! probable world (`tablog mpe`) and the proofs of `tablog explain` (they entail the query and
//! their added masses sum to its probability). A second generator puts all six atoms in one
//! stratum (positive recursion only): large cyclic components, both the linear ones (solved by
//! elimination) and those where a body joins two members (iterated).

mod common;

use proptest::prelude::*;
use std::path::Path;
use tablog_core::session::{RunOptions, Session};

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
    let options: Vec<BoxedStrategy<Literal>> = vec![
        (0..nfacts, any::<bool>())
            .prop_map(|(f, pos)| Literal::Fact(f, pos))
            .boxed(),
        (0..2usize).prop_map(Literal::Ad).boxed(),
    ];
    common::stratified_literal(head, 6, |a| stratum(a, one), options, Literal::Atom)
}

fn program(one: bool) -> impl Strategy<Value = Program> {
    (1usize..=10).prop_flat_map(move |nfacts| {
        let facts = proptest::collection::vec(1u32..=9, nfacts);
        let ad = (1u32..=5, 1u32..=4);
        let rules = proptest::collection::vec(
            (0usize..6).prop_flat_map(move |h| {
                (
                    Just(h),
                    proptest::collection::vec(literal(h, nfacts, one), 1..=3),
                )
            }),
            1..=if one { 14 } else { 9 },
        );
        let evidence = proptest::option::of((0usize..6, any::<bool>()));
        (facts, ad, rules, evidence).prop_map(move |(facts, ad, rules, evidence)| Program {
            facts,
            ad,
            rules,
            evidence,
            one_stratum: one,
        })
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

/// Every possible world: its probability, the facts (bit i = f_i), the AD outcome (0 = x0,
/// 1 = x1, 2 = none) and the derived atoms.
fn worlds(p: &Program) -> Vec<(f64, u32, usize, [bool; 6])> {
    let n = p.facts.len();
    let (pa, pb) = (p.ad.0 as f64 / 10.0, p.ad.1 as f64 / 10.0);
    let mut out = Vec::new();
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
            let strata = if p.one_stratum { 1 } else { 3 };
            let truth = common::derive(
                &p.rules,
                strata,
                |a| stratum(a, p.one_stratum),
                |l, truth: &[bool; 6]| match *l {
                    Literal::Fact(f, pos) => (mask >> f & 1 == 1) == pos,
                    Literal::Ad(x) => ad == x,
                    Literal::Atom(a, pos) => truth[a] == pos,
                },
            );
            out.push((w, mask, ad, truth));
        }
    }
    out
}

fn satisfies_evidence(p: &Program, truth: &[bool; 6]) -> bool {
    p.evidence.is_none_or(|(a, v)| truth[a] == v)
}

/// Exact marginals by enumerating every world; `None` if the evidence has probability 0.
fn brute_force(p: &Program) -> Option<Vec<f64>> {
    let mut totals = [0.0; 6];
    let mut z = 0.0;
    for (w, _, _, truth) in worlds(p) {
        if !satisfies_evidence(p, &truth) {
            continue;
        }
        z += w;
        for a in 0..6 {
            if truth[a] {
                totals[a] += w;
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
    session
        .load_source("random.pl", &text, Path::new("."))
        .expect("generated programs parse");
    let result = session.probabilities(&RunOptions::default());
    match brute_force(p) {
        None => {
            let diags = result.expect_err("zero-probability evidence must be rejected");
            prop_assert_eq!(diags[0].class.name(), "InconsistentEvidenceError");
        }
        Some(expected) => {
            let answers = result.map_err(|d| TestCaseError::fail(format!("{:?}\n{text}", d[0])))?;
            prop_assert_eq!(answers.results.len(), 6);
            for (i, answer) in answers.results.iter().enumerate() {
                let value = answer.probability;
                prop_assert_eq!(answer.name(), format!("a{i}"));
                prop_assert!(
                    (value - expected[i]).abs() < 1e-9,
                    "a{}: {} vs {}\n{}",
                    i,
                    value,
                    expected[i],
                    text
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]
    /// MPE (with every fact and AD head queried, so that all of them are relevant): the score
    /// is the largest `P(w ∧ e)` over the worlds, and the printed world has that probability,
    /// satisfies the evidence and gives every derived query its value.
    #[test]
    fn mpe_equals_enumeration(p in program(false)) {
        let mut text = source(&p);
        for i in 0..p.facts.len() {
            text.push_str(&format!("query(f{i}).\n"));
        }
        text.push_str("query(x0).\nquery(x1).\n");
        let mut session = Session::new();
        session.load_source("random.pl", &text, Path::new(".")).expect("generated programs parse");
        let result = session.mpe(&RunOptions::default());
        let all = worlds(&p);
        let best = all.iter().filter(|(_, _, _, t)| satisfies_evidence(&p, t)).map(|w| w.0).fold(0.0, f64::max);
        if best <= 1e-12 {
            let diags = result.expect_err("zero-probability evidence must be rejected");
            prop_assert_eq!(diags[0].class.name(), "InconsistentEvidenceError");
            return Ok(());
        }
        let (mpe, _) = result.map_err(|d| TestCaseError::fail(format!("{:?}\n{text}", d[0])))?;
        let score = mpe.log_probability.exp();
        prop_assert!((score - best).abs() <= 1e-9 * best.max(1e-300) + 1e-15, "score {} vs {}\n{}", score, best, text);
        let value = |name: &str| mpe.queries.iter().find(|l| l.term.as_atom() == Some(name)).map(|l| l.value);
        let mask: u32 = (0..p.facts.len()).filter(|&i| value(&format!("f{i}")) == Some(true)).map(|i| 1 << i).sum();
        let ad = match (value("x0"), value("x1")) {
            (Some(true), _) => 0,
            (_, Some(true)) => 1,
            _ => 2,
        };
        let world = all.iter().find(|(_, m, a, _)| *m == mask && *a == ad).expect("the printed world exists");
        prop_assert!((world.0 - best).abs() <= 1e-9 * best, "printed world {} vs best {}\n{}", world.0, best, text);
        prop_assert!(satisfies_evidence(&p, &world.3), "the printed world violates the evidence\n{}", text);
        for a in 0..6 {
            if let Some(v) = value(&format!("a{a}")) {
                prop_assert_eq!(v, world.3[a], "a{} in the printed world\n{}", a, text);
            }
        }
    }
}

/// Whether a world (facts `mask`, AD outcome `ad`) satisfies a proof's signed choices.
fn world_satisfies(mask: u32, ad: usize, literals: &[tablog_core::Literal]) -> bool {
    literals.iter().all(|l| {
        let holds = match l.term.as_atom().expect("choices are atoms") {
            "x0" => ad == 0,
            "x1" => ad == 1,
            f => mask >> f[1..].parse::<u32>().expect("fact name f<i>") & 1 == 1,
        };
        holds == l.value
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    /// Explain: every proof entails its query in every world, no proof contains another, and
    /// the masses the proofs add sum to `P(q)` (so they cover the query).
    #[test]
    fn explain_proofs_entail_and_cover(p in program(false)) {
        let mut text = source(&p);
        text = text.lines().filter(|l| !l.starts_with("evidence(")).map(|l| format!("{l}\n")).collect();
        let mut session = Session::new();
        session.load_source("random.pl", &text, Path::new(".")).expect("generated programs parse");
        let (queries, _) = session.explain(&RunOptions::default()).map_err(|d| TestCaseError::fail(format!("{:?}\n{text}", d[0])))?;
        let all = worlds(&Program { evidence: None, ..p.clone() });
        for q in &queries {
            let name = q.term.to_string();
            let a: usize = name[1..].parse().expect("query a<i>");
            let exact: f64 = all.iter().filter(|w| w.3[a]).map(|w| w.0).sum();
            prop_assert!((q.probability - exact).abs() < 1e-9, "P({}) = {} vs {}\n{}", name, q.probability, exact, text);
            let proofs = q.proofs.clone().unwrap_or_default();
            let added: f64 = proofs.iter().map(|pr| pr.added).sum();
            prop_assert!((added - exact).abs() < 1e-9, "{}: proofs add up to {} of {}\n{}", name, added, exact, text);
            let entails = |lits: &[tablog_core::Literal]| all.iter().filter(|w| world_satisfies(w.1, w.2, lits)).all(|w| w.3[a]);
            for pr in &proofs {
                prop_assert!(entails(&pr.literals), "{} :- {:?} does not entail it\n{}", name, pr.literals, text);
            }
            for (i, x) in proofs.iter().enumerate() {
                for (j, y) in proofs.iter().enumerate() {
                    prop_assert!(i == j || !x.literals.iter().all(|l| y.literals.contains(l)), "{}: {:?} absorbs {:?}\n{}", name, x.literals, y.literals, text);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]
    /// Anytime bounds (`tablog prob --bounds`): stopped after any number of splits they contain
    /// the exact value, and once the search has finished they meet it.
    #[test]
    fn bounds_contain_enumeration(p in program(false), stops in proptest::collection::vec(0u64..40, 3)) {
        check_bounds(&p, &stops)?;
    }

    #[test]
    fn cyclic_bounds_contain_enumeration(p in program(true), stops in proptest::collection::vec(0u64..40, 3)) {
        check_bounds(&p, &stops)?;
    }
}

fn check_bounds(p: &Program, stops: &[u64]) -> Result<(), TestCaseError> {
    use tablog_core::bounds::BoundsOptions;
    let text = source(p);
    let mut session = Session::new();
    session
        .load_source("random.pl", &text, Path::new("."))
        .expect("generated programs parse");
    let expected = brute_force(p);
    for &stop in stops.iter().chain([&u64::MAX]) {
        let search = BoundsOptions {
            max_expansions: stop,
            ..BoundsOptions::default()
        };
        let result = session.bounds(&RunOptions::default(), &search);
        let Some(expected) = &expected else {
            // Impossible evidence: an error once the search has seen all of it.
            if stop == u64::MAX {
                let diags = result.expect_err("zero-probability evidence must be rejected");
                prop_assert_eq!(diags[0].class.name(), "InconsistentEvidenceError");
            }
            continue;
        };
        let (bounds, _) = result.map_err(|d| TestCaseError::fail(format!("{:?}\n{text}", d[0])))?;
        prop_assert_eq!(bounds.results.len(), 6);
        for (i, b) in bounds.results.iter().enumerate() {
            prop_assert_eq!(b.name(), format!("a{i}"));
            prop_assert!(
                b.lower <= expected[i] + 1e-9 && expected[i] <= b.upper + 1e-9,
                "a{} after {} splits: [{}, {}] misses {}\n{}",
                i,
                stop,
                b.lower,
                b.upper,
                expected[i],
                text
            );
            if stop == u64::MAX {
                prop_assert!(
                    b.upper - b.lower < 1e-9,
                    "a{}: [{}, {}] did not meet at {}\n{}",
                    i,
                    b.lower,
                    b.upper,
                    expected[i],
                    text
                );
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]
    /// `tablog ground --format pl` runs again to the same answers, and the weighted model
    /// count of `--format cnf` gives them too (cycles unrolled into derivation levels).
    #[test]
    fn exported_ground_programs_keep_the_answers(p in program(false)) {
        check_export(&p)?;
    }

    #[test]
    fn exported_cyclic_ground_programs_keep_the_answers(p in program(true)) {
        check_export(&p)?;
    }
}

fn check_export(p: &Program) -> Result<(), TestCaseError> {
    use tablog_core::ground::export::{export, ExportFormat};
    let Some(expected) = brute_force(p) else {
        return Ok(());
    };
    let text = source(p);
    let mut session = Session::new();
    session
        .load_source("random.pl", &text, Path::new("."))
        .expect("generated programs parse");
    let (gp, _) = session.ground(&RunOptions::default()).expect("grounds");
    let exported = export(&gp, ExportFormat::Prolog, &|n, a| {
        session.builtins().is_builtin(n, a)
    })
    .expect("pl export");
    let mut again = Session::new();
    again
        .load_source("ground.pl", &exported, Path::new("."))
        .map_err(|d| TestCaseError::fail(format!("{:?}\n{exported}", d[0])))?;
    let answers = again
        .probabilities(&RunOptions::default())
        .map_err(|d| TestCaseError::fail(format!("{:?}\n{exported}", d[0])))?;
    prop_assert_eq!(answers.results.len(), 6);
    for answer in &answers.results {
        let i: usize = answer.name()[1..].parse().expect("a<i>");
        prop_assert!(
            (answer.probability - expected[i]).abs() < 1e-9,
            "pl export: {} is {}, not {}\n{}\n{}",
            answer.name(),
            answer.probability,
            expected[i],
            text,
            exported
        );
    }
    let cyclic = gp.all_components().iter().any(|scc| gp.is_cyclic(scc));
    use tablog_core::ground::bayes_net::{bayes_net, NetFormat};
    match bayes_net(&gp, NetFormat::Hugin) {
        Err(d) => prop_assert!(cyclic, "{:?}", d[0]),
        Ok(net) => {
            for (name, value) in network_marginals(&net) {
                let i: usize = name[1..].parse().expect("a<i>");
                prop_assert!(
                    (value - expected[i]).abs() < 1e-9,
                    "bn export: {} is {}, not {}\n{}\n{}",
                    name,
                    value,
                    expected[i],
                    text,
                    net
                );
            }
        }
    }
    match export(&gp, ExportFormat::Cnf, &|n, a| {
        session.builtins().is_builtin(n, a)
    }) {
        Err(d) => prop_assert!(false, "cnf export refused: {:?}\n{}", d[0], text),
        Ok(cnf) => {
            for (name, value) in weighted_model_count(&cnf) {
                let i: usize = name[1..].parse().expect("a<i>");
                prop_assert!(
                    (value - expected[i]).abs() < 1e-9,
                    "cnf export: {} is {}, not {}\n{}\n{}",
                    name,
                    value,
                    expected[i],
                    text,
                    cnf
                );
            }
        }
    }
    Ok(())
}

/// Each query of a weighted CNF (`c query V name`, `c p weight L W 0`, clauses) with its
/// probability given the CNF: WMC(F ∧ q) / WMC(F), over every assignment of the weighted
/// variables (the rest follow by unit propagation, as the CNF defines them).
fn weighted_model_count(cnf: &str) -> Vec<(String, f64)> {
    let mut queries = Vec::new();
    let mut weights: std::collections::BTreeMap<i64, f64> = Default::default();
    let mut clauses: Vec<Vec<i64>> = Vec::new();
    let mut vars = 0usize;
    for line in cnf.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words[..] {
            ["c", "query", v, name] => queries.push((v.parse::<i64>().unwrap(), name.to_string())),
            ["c", "p", "weight", l, w, "0"] => {
                weights.insert(l.parse().unwrap(), w.parse().unwrap());
            }
            ["p", "cnf", v, _] => vars = v.parse().unwrap(),
            ["c", ..] => {}
            _ => {
                let lits: Vec<i64> = words.iter().map(|w| w.parse().unwrap()).collect();
                assert_eq!(lits.last(), Some(&0), "{line}");
                clauses.push(lits[..lits.len() - 1].to_vec());
            }
        }
    }
    let coins: Vec<i64> = weights.keys().copied().filter(|&l| l > 0).collect();
    assert!(coins.len() <= 16, "{} weighted variables", coins.len());
    let (mut total, mut true_mass) = (0.0, vec![0.0; queries.len()]);
    for mask in 0u32..1 << coins.len() {
        let mut value: Vec<Option<bool>> = vec![None; vars + 1];
        let mut weight = 1.0;
        for (k, &c) in coins.iter().enumerate() {
            let on = mask >> k & 1 == 1;
            value[c as usize] = Some(on);
            weight *= weights[&if on { c } else { -c }];
        }
        let holds =
            |value: &[Option<bool>], l: i64| value[l.unsigned_abs() as usize].map(|v| v == (l > 0));
        let mut consistent = true;
        loop {
            let mut changed = false;
            for clause in &clauses {
                if clause.iter().any(|&l| holds(&value, l) == Some(true)) {
                    continue;
                }
                let open: Vec<i64> = clause
                    .iter()
                    .copied()
                    .filter(|&l| holds(&value, l).is_none())
                    .collect();
                match open[..] {
                    [] => consistent = false,
                    [l] => {
                        value[l.unsigned_abs() as usize] = Some(l > 0);
                        changed = true;
                    }
                    _ => {}
                }
            }
            if !changed || !consistent {
                break;
            }
        }
        if !consistent {
            continue;
        }
        assert!(
            value[1..].iter().all(Option::is_some),
            "the CNF leaves a variable open"
        );
        total += weight;
        for (k, &(q, _)) in queries.iter().enumerate() {
            if q != 0 && holds(&value, q) == Some(true) {
                true_mass[k] += weight;
            }
        }
    }
    queries
        .into_iter()
        .zip(true_mass)
        .map(|((_, name), mass)| (name, mass / total))
        .collect()
}

/// Each query of a Hugin network written by `tablog bn` (`% query TERM (VAR)` notes) with its
/// probability given the `% evidence VAR = VALUE` notes: the root variables are enumerated,
/// every other table must be deterministic (0/1 rows) and is read off in file order.
fn network_marginals(net: &str) -> Vec<(String, f64)> {
    let mut queries: Vec<(String, String, bool)> = Vec::new();
    let mut evidence: Vec<(String, bool)> = Vec::new();
    let mut states: Vec<(String, usize)> = Vec::new();
    let mut potentials: Vec<(String, Vec<String>, Vec<f64>)> = Vec::new();
    let mut lines = net.lines();
    while let Some(line) = lines.next() {
        if let Some(q) = line.strip_prefix("% query ") {
            let (term, var) = q.rsplit_once(" (").expect("query note");
            let var = var.trim_end_matches(')');
            let (var, positive) = match var.strip_prefix("not ") {
                Some(v) => (v, false),
                None => (var, true),
            };
            queries.push((term.to_string(), var.to_string(), positive));
        } else if let Some(e) = line.strip_prefix("% evidence ") {
            let (var, value) = e.split_once(" = ").expect("evidence note");
            evidence.push((var.to_string(), value == "true"));
        } else if let Some(name) = line.strip_prefix("node ") {
            let states_line = lines
                .by_ref()
                .find(|l| l.contains("states"))
                .expect("states");
            states.push((name.to_string(), states_line.matches('"').count() / 2));
        } else if let Some(head) = line.strip_prefix("potential (") {
            let head = head.trim_end_matches(')');
            let (var, parents) = match head.split_once(" | ") {
                Some((v, p)) => (v, p.split(' ').map(str::to_string).collect()),
                None => (head, Vec::new()),
            };
            let data = lines.by_ref().find(|l| l.contains("data")).expect("data");
            let numbers = data
                .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                .filter(|w| !w.is_empty())
                .map(|w| w.parse::<f64>().expect("a number"))
                .collect();
            potentials.push((var.to_string(), parents, numbers));
        }
    }
    let size: std::collections::HashMap<&str, usize> =
        states.iter().map(|(n, k)| (n.as_str(), *k)).collect();
    let roots: Vec<&(String, Vec<String>, Vec<f64>)> =
        potentials.iter().filter(|p| p.1.is_empty()).collect();
    let worlds: usize = roots.iter().map(|r| size[r.0.as_str()]).product();
    assert!(worlds <= 1 << 16, "{worlds} root assignments");
    let (mut total, mut mass) = (0.0, vec![0.0; queries.len()]);
    for w in 0..worlds {
        let mut value: std::collections::HashMap<&str, usize> = Default::default();
        let (mut rest, mut weight) = (w, 1.0);
        for r in &roots {
            let k = size[r.0.as_str()];
            value.insert(r.0.as_str(), rest % k);
            weight *= r.2[rest % k];
            rest /= k;
        }
        for (var, parents, table) in potentials.iter().filter(|p| !p.1.is_empty()) {
            let row = parents
                .iter()
                .fold(0, |row, p| row * size[p.as_str()] + value[p.as_str()]);
            let k = size[var.as_str()];
            let cells = &table[row * k..(row + 1) * k];
            let chosen = cells
                .iter()
                .position(|&c| c == 1.0)
                .expect("a deterministic row");
            assert!(
                cells.iter().filter(|&&c| c != 0.0).count() == 1,
                "{var}: {cells:?}"
            );
            value.insert(var.as_str(), chosen);
        }
        if evidence.iter().any(|(v, b)| (value[v.as_str()] == 1) != *b) {
            continue;
        }
        total += weight;
        for (k, (_, var, positive)) in queries.iter().enumerate() {
            if (value[var.as_str()] == 1) == *positive {
                mass[k] += weight;
            }
        }
    }
    queries
        .into_iter()
        .zip(mass)
        .map(|((term, _, _), m)| (term, m / total))
        .collect()
}

/// A node of more conditions than one table takes is split into a tree of helpers: an OR of
/// twenty facts and an AND of twelve keep their probabilities.
#[test]
fn wide_network_nodes_are_split_and_keep_the_answers() {
    use tablog_core::ground::bayes_net::{bayes_net, NetFormat};
    let mut text = String::new();
    for i in 0..12 {
        text.push_str(&format!("0.{}::f{i}.\nany :- f{i}.\n", i % 9 + 1));
    }
    let body: Vec<String> = (0..12).map(|i| format!("f{i}")).collect();
    text.push_str(&format!(
        "all :- {}.\nquery(any).\nquery(all).\n",
        body.join(", ")
    ));
    let mut session = Session::new();
    session
        .load_source("wide.pl", &text, Path::new("."))
        .expect("parses");
    let (gp, _) = session.ground(&RunOptions::default()).expect("grounds");
    let net = bayes_net(&gp, NetFormat::Hugin).expect("acyclic");
    assert!(net.contains("any__"), "the OR is split:\n{net}");
    let probs: Vec<f64> = (0..12).map(|i| f64::from(i % 9 + 1) / 10.0).collect();
    let all: f64 = probs.iter().product();
    let any = 1.0 - probs.iter().map(|p| 1.0 - p).product::<f64>();
    for (name, value) in network_marginals(&net) {
        let want = if name == "any" { any } else { all };
        assert!((value - want).abs() < 1e-12, "{name}: {value} vs {want}");
    }
}
