//! Differential test against an independent oracle: on random small programs with non-ground
//! calls (see `sld/generate.rs`), tablog's probability of every query answer equals the sum,
//! over all possible worlds, of the worlds' probabilities where a plain SLD interpreter
//! (`sld/interpreter.rs`, no tables, no code shared with the engine) finds that answer, given
//! the evidence, to 1e-9. A world fixes the outcome of each ground instance of each
//! probabilistic clause; the worlds are enumerated lazily, only as far as the runs consult them.
//!
//! `TABLOG_ORACLE_PROGRAMS=N` sets how many programs run (default 200, the CI count);
//! `TABLOG_ORACLE_SEED=S` runs the one program of seed S and prints it;
//! `TABLOG_ORACLE_DUMP=DIR` also writes every program to `DIR/seed<S>.pl` (to run the
//! reference ProbLog on them: `scripts/check_random_against_problog.py`).

#[path = "sld/generate.rs"]
mod generate;
#[path = "sld/interpreter.rs"]
mod interpreter;

use generate::Program;
use interpreter::{Clause, Machine, Term, Undecided};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use tablog_core::eliminate;
use tablog_core::ground::export::{export, ExportFormat};
use tablog_core::session::{RunOptions, Session};

const MAX_STEPS: u64 = 200_000;

/// Programs whose answers variable elimination gave too (acyclic ones, without budgets).
static ELIMINATED: AtomicUsize = AtomicUsize::new(0);

/// What the oracle found for one program.
enum Verdict {
    /// Each query answer's probability given the evidence.
    Answers(BTreeMap<String, f64>),
    /// The evidence has probability zero.
    ImpossibleEvidence,
    /// The oracle cannot decide (and says why): the program is not compared.
    Skip(String),
}

/// The program's clauses for the interpreter: every outcome of choice group `g` gets
/// `'$choice'(g, k, Vars)` at the end of its body, `Vars` being all the clause's variables
/// (ProbLog's choice per ground instance of the clause). Also each group's probabilities.
fn choice_clauses(p: &Program) -> (Vec<Clause>, Vec<Vec<f64>>) {
    let mut clauses = p.clauses.clone();
    let mut groups = Vec::new();
    for (g, choice) in p.choices.iter().enumerate() {
        // One instance of the group per ground instance of all its heads and its body, so
        // every outcome names the same instances.
        let mut vars = Vec::new();
        for (_, clause) in &choice.outcomes {
            for t in std::iter::once(&clause.head).chain(&clause.body) {
                variables(t, &mut vars);
            }
        }
        let list = vars.iter().rev().fold(Term::atom("[]"), |tail, &v| {
            Term::Compound(".".into(), vec![Term::Var(v), tail])
        });
        for (k, (_, clause)) in choice.outcomes.iter().enumerate() {
            let list = list.clone();
            let mut c = clause.clone();
            c.body.push(Term::compound(
                "$choice",
                vec![Term::atom(&g.to_string()), Term::atom(&k.to_string()), list],
            ));
            clauses.push(c);
        }
        groups.push(choice.outcomes.iter().map(|o| o.0).collect());
    }
    (clauses, groups)
}

fn variables(t: &Term, out: &mut Vec<usize>) {
    match t {
        Term::Var(v) if !out.contains(v) => out.push(*v),
        Term::Compound(_, args) => args.iter().for_each(|a| variables(a, out)),
        _ => {}
    }
}

fn has_variables(t: &Term) -> bool {
    match t {
        Term::Var(_) => true,
        Term::Compound(_, args) => args.iter().any(has_variables),
        _ => false,
    }
}

/// The answers of every query and whether the evidence holds, in one (partial) world.
fn world_answers(m: &mut Machine, p: &Program) -> Result<(Vec<Vec<Term>>, bool), Undecided> {
    let mut answers = Vec::new();
    for q in &p.queries {
        answers.push(m.answers(q)?);
    }
    let holds = match &p.evidence {
        None => true,
        Some((atom, value)) => m.answers(atom)?.is_empty() != *value,
    };
    Ok((answers, holds))
}

/// Most partial worlds one program may need.
const MAX_WORLDS: usize = 1_500;

/// Every world the queries and evidence can tell apart, decided lazily: a run that meets an
/// undecided choice instance is repeated once per outcome of it (and once for none).
fn explore(
    m: &mut Machine,
    p: &Program,
    groups: &[Vec<f64>],
    weight: f64,
    out: &mut Vec<(f64, Vec<Vec<Term>>, bool)>,
) -> Result<(), String> {
    if out.len() > MAX_WORLDS {
        return Err("too many worlds".into());
    }
    match world_answers(m, p) {
        Ok((answers, holds)) => {
            out.push((weight, answers, holds));
            Ok(())
        }
        Err(Undecided::Need(g, key)) => {
            let probs = &groups[g];
            let none = 1.0 - probs.iter().sum::<f64>();
            let outcomes = probs
                .iter()
                .copied()
                .enumerate()
                .chain(std::iter::once((usize::MAX, none)));
            for (k, q) in outcomes {
                if q <= 1e-12 {
                    continue;
                }
                m.world.insert(key.clone(), k);
                let r = explore(m, p, groups, weight * q, out);
                m.world.remove(&key);
                r?;
            }
            Ok(())
        }
        Err(e) => Err(format!("{e:?}")),
    }
}

fn oracle(p: &Program) -> Verdict {
    let (clauses, groups) = choice_clauses(p);
    let bounds: &[usize] = if p.recursive { &[4, 6] } else { &[1000] };
    let mut per_bound: Vec<(BTreeMap<String, f64>, f64)> = Vec::new();
    for &nesting in bounds {
        let mut m = Machine::new(&clauses, nesting, MAX_STEPS);
        let mut worlds = Vec::new();
        if let Err(why) = explore(&mut m, p, &groups, 1.0, &mut worlds) {
            return Verdict::Skip(why);
        }
        let mut totals: BTreeMap<String, f64> = BTreeMap::new();
        let mut z = 0.0;
        for (w, answers, holds) in &worlds {
            for a in answers.iter().flatten() {
                if has_variables(a) {
                    return Verdict::Skip(format!("non-ground answer {a}"));
                }
                totals.entry(a.to_string()).or_insert(0.0);
            }
            if !holds {
                continue;
            }
            z += w;
            for a in answers.iter().flatten() {
                *totals.get_mut(&a.to_string()).unwrap() += w;
            }
        }
        per_bound.push((totals, z));
    }
    if per_bound.windows(2).any(|w| {
        w[0].0.len() != w[1].0.len()
            || w[0]
                .0
                .iter()
                .zip(&w[1].0)
                .any(|(a, b)| a.0 != b.0 || (a.1 - b.1).abs() > 1e-12)
    }) {
        return Verdict::Skip("deeper recursion finds more".into());
    }
    let (totals, z) = per_bound.pop().unwrap();
    if z <= 1e-12 {
        return Verdict::ImpossibleEvidence;
    }
    Verdict::Answers(totals.into_iter().map(|(k, v)| (k, v / z)).collect())
}

/// Elimination within 20 s (the order it computes looks at the deadline).
fn elimination_budget() -> eliminate::Options {
    eliminate::Options {
        deadline: Some(std::time::Instant::now() + std::time::Duration::from_secs(20)),
        ..eliminate::Options::default()
    }
}

/// Compares tablog with the oracle on one program: `Ok(None)` compared, `Ok(Some(why))`
/// skipped.
fn check(seed: u64) -> Result<Option<String>, String> {
    let p = generate::program(seed);
    let verdict = oracle(&p);
    let mut session = Session::new();
    let loaded = session.load_source("random.pl", &p.text, Path::new("."));
    let result = loaded.and_then(|_| session.probabilities(&RunOptions::default()));
    let fail = |what: String| Err(format!("seed {seed}: {what}\n{}", p.text));
    match verdict {
        Verdict::Skip(why) => Ok(Some(why)),
        Verdict::ImpossibleEvidence => match result {
            Err(d) if d[0].class.name() == "InconsistentEvidenceError" => {
                let eliminated = session
                    .clone()
                    .ground(&RunOptions::default())
                    .map(|(gp, _)| eliminate::marginals(&gp, &elimination_budget()));
                match eliminated {
                    Ok(Ok(Ok(_))) => fail("elimination answered impossible evidence".into()),
                    _ => Ok(None),
                }
            }
            Err(d) => fail(format!(
                "expected InconsistentEvidenceError, got {:?}",
                d[0]
            )),
            Ok(a) => fail(format!(
                "expected InconsistentEvidenceError, got {} answers",
                a.results.len()
            )),
        },
        Verdict::Answers(expected) => {
            let answers = match result {
                Ok(a) => a,
                // A documented budget (2^20 lists of a collected goal), not a wrong answer.
                Err(d) if d[0].code == "tablog::builtin::collect_budget" => {
                    return Ok(Some("tablog's findall budget".into()))
                }
                Err(d) => return fail(format!("tablog failed: {:?}", d[0])),
            };
            let mut got: BTreeMap<String, f64> = BTreeMap::new();
            for a in &answers.results {
                got.insert(a.name(), a.probability);
            }
            for (name, &value) in &got {
                let want = expected.get(name).copied().unwrap_or(0.0);
                if (value - want).abs() > 1e-9 {
                    return fail(format!("{name}: tablog {value}, oracle {want}"));
                }
            }
            for (name, &want) in &expected {
                if want > 1e-9 && !got.contains_key(name) {
                    return fail(format!("{name} missing (oracle {want})"));
                }
            }
            // Variable elimination, where it applies, gives the same answers.
            let (gp, _) = session
                .clone()
                .ground(&RunOptions::default())
                .map_err(|d| format!("seed {seed}: grounding again failed: {:?}", d[0]))?;
            // Past 50,000 bodies (seed 5701's findall/3 lists give half a million) building the
            // factor graph alone takes minutes: elimination is for small programs.
            let eliminated = if gp.bodies.len() > 50_000 {
                Err(eliminate::Refusal::Scope("too large for this test"))
            } else {
                eliminate::marginals(&gp, &elimination_budget())
            };
            match eliminated {
                Ok(Ok((values, _))) => {
                    ELIMINATED.fetch_add(1, Ordering::Relaxed);
                    for (q, value) in gp.queries.iter().zip(values) {
                        let want = got.get(&q.name()).copied().unwrap_or(0.0);
                        if (value - want).abs() > 1e-9 {
                            return fail(format!(
                                "elimination: {} is {value}, not {want}",
                                q.name()
                            ));
                        }
                    }
                }
                Ok(Err(d)) => return fail(format!("elimination failed: {:?}", d[0])),
                Err(_) => {}
            }
            // The exported ground program (`tablog ground`) runs again to the same answers.
            let builtin = |n: &str, a: usize| session.builtins().is_builtin(n, a);
            let exported = session
                .clone()
                .ground(&RunOptions::default())
                .and_then(|(gp, _)| export(&gp, ExportFormat::Prolog, &builtin))
                .map_err(|d| format!("seed {seed}: export failed: {:?}", d[0]))?;
            let mut again = Session::new();
            let rerun = again
                .load_source("ground.pl", &exported, Path::new("."))
                .and_then(|_| again.probabilities(&RunOptions::default()))
                .map_err(|d| format!("seed {seed}: the export fails: {:?}\n{exported}", d[0]))?;
            for a in &rerun.results {
                let want = got.get(&a.name()).copied().unwrap_or(0.0);
                if (a.probability - want).abs() > 1e-9 {
                    return fail(format!(
                        "export: {} is {}, not {want}\n{exported}",
                        a.name(),
                        a.probability
                    ));
                }
            }
            if rerun.results.len() != got.len() {
                return fail(format!(
                    "export: {} answers, not {}\n{exported}",
                    rerun.results.len(),
                    got.len()
                ));
            }
            Ok(None)
        }
    }
}

#[test]
fn tablog_equals_sld_oracle_on_random_programs() {
    // The interpreter recurses once per goal: give it room.
    std::thread::Builder::new()
        .stack_size(1 << 28)
        .spawn(run_programs)
        .unwrap()
        .join()
        .unwrap();
}

fn run_programs() {
    if let Ok(seed) = std::env::var("TABLOG_ORACLE_SEED") {
        let seed: u64 = seed.parse().expect("a number");
        println!("{}", generate::program(seed).text);
        if let Err(e) = check(seed) {
            panic!("{e}");
        }
        return;
    }
    let count: u64 = std::env::var("TABLOG_ORACLE_PROGRAMS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let mut compared = 0;
    let mut failures = Vec::new();
    let mut skipped: BTreeMap<String, usize> = BTreeMap::new();
    // Seeds to leave out of a long run, `TABLOG_ORACLE_SKIP=5701,...` (seed 5701's half a
    // million ground bodies take minutes in the re-run of its export).
    let skip: Vec<u64> = std::env::var("TABLOG_ORACLE_SKIP")
        .map(|s| s.split(',').filter_map(|n| n.trim().parse().ok()).collect())
        .unwrap_or_default();
    for seed in (0..count).filter(|s| !skip.contains(s)) {
        if std::env::var_os("TABLOG_ORACLE_TRACE").is_some() {
            eprintln!("seed {seed}");
        }
        if let Some(dir) = std::env::var_os("TABLOG_ORACLE_DUMP") {
            let path = Path::new(&dir).join(format!("seed{seed}.pl"));
            std::fs::write(path, generate::program(seed).text).expect("writable dump directory");
        }
        match check(seed) {
            Ok(None) => compared += 1,
            Ok(Some(why)) => *skipped.entry(why).or_default() += 1,
            Err(e) => failures.push(e),
        }
    }
    let eliminated = ELIMINATED.load(Ordering::Relaxed);
    println!(
        "compared {compared} of {count} programs ({} differ; {eliminated} also by variable elimination)",
        failures.len()
    );
    for (why, n) in &skipped {
        println!("  skipped {n}: {why}");
    }
    for f in &failures {
        println!("  differs: {}", f.lines().next().unwrap_or(""));
    }
    assert!(
        failures.is_empty(),
        "{} programs differ; the first:\n{}",
        failures.len(),
        failures[0]
    );
    // The generator must keep producing comparable programs (a regression would silently skip).
    assert!(
        compared * 10 >= count * 6,
        "only {compared} of {count} programs were compared"
    );
    assert!(
        eliminated as u64 * 5 >= compared,
        "variable elimination answered only {eliminated} of {compared}"
    );
}
