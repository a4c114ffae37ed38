//! Exact marginals by the better of two methods: ground program → answers (and the answers of
//! a compiled circuit, [`answers`]). The BDD pipeline
//! (compile, then evaluate) answers every program it finishes within a small node budget, so
//! small and medium programs keep its answers to the last digit; an acyclic program it does
//! not finish that quickly goes to variable elimination ([`crate::eliminate`]), which is
//! exponential only in the width of the program's tree decomposition (a grid-shaped Bayesian
//! network: about 2^(row width), where an ordered BDD needs far more). Everything else, and an
//! elimination refused as too wide, continues with the BDD under the run's own budgets.

use super::approximate::is_budget;
use super::{Answer, Answers, ExactMethod, RunOptions, Session};
use crate::circuit::Circuit;
use crate::diagnostics::{Diagnostic, ErrorClass};
use crate::eliminate::{self, Prepared, Refusal};
use crate::evaluate;
use crate::ground::ground_program::GroundProgram;
use std::time::{Duration, Instant};

/// How large the BDD may grow before an acyclic program goes to variable elimination: a
/// node count, not a time, so that the choice (and the answers' last digits) does not depend
/// on the machine's load (about 0.3 s of compilation on this project's machines).
const BDD_ATTEMPT_NODES: usize = 1 << 19;

/// The largest table elimination may build (entries of 8 bytes), within the memory budget.
const MAX_TABLE: usize = 1 << 24;

/// Exact answers with what gave them: the circuit (which the REPL keeps for its next
/// questions) or variable elimination (nothing to keep).
pub enum Exact {
    Circuit(Box<Circuit<'static>>, Answers),
    Eliminated(Answers),
}

impl Exact {
    pub fn answers(self) -> Answers {
        match self {
            Exact::Circuit(_, a) | Exact::Eliminated(a) => a,
        }
    }
}

impl Session {
    /// The answers of `gp` (with what grounding printed, `output`), exactly, by the BDD
    /// pipeline or by variable elimination (see the module header); the stages are timed as
    /// `compile` and `evaluate`, or `eliminate`.
    pub fn exact_answers(
        &mut self,
        gp: &GroundProgram,
        output: String,
        options: &RunOptions,
    ) -> Result<Answers, Vec<Diagnostic>> {
        self.exact(gp, output, options).map(Exact::answers)
    }

    /// [`Session::exact_answers`] with the circuit, when one gave them.
    pub fn exact(
        &mut self,
        gp: &GroundProgram,
        output: String,
        options: &RunOptions,
    ) -> Result<Exact, Vec<Diagnostic>> {
        if options.logspace || options.method == ExactMethod::Circuit || !eliminate::in_scope(gp) {
            return self.by_circuit(gp, output, options);
        }
        let mut attempt = options.clone();
        attempt.compile.max_nodes = options.compile.max_nodes.min(BDD_ATTEMPT_NODES);
        let spent = match self.compile(gp, &attempt) {
            Ok(mut circuit) => {
                // Whoever builds on the circuit later has the run's own budget.
                circuit.bdd.max_nodes = options.compile.max_nodes;
                let answers = self.answers(gp, &circuit, output, options)?;
                return Ok(Exact::Circuit(Box::new(circuit), answers));
            }
            Err(d) if is_budget(&d) => d,
            Err(d) => return Err(d),
        };
        // Without elimination the BDD runs again under the run's own budgets, unless the
        // attempt already ran out of one of them (time, memory, or nodes no smaller).
        let attempt_was_the_run = spent[0].code != "tablog::circuit::node_budget"
            || attempt.compile.max_nodes == options.compile.max_nodes;
        let fall_back = |session: &mut Session| {
            if attempt_was_the_run {
                Err(spent.clone())
            } else {
                session.by_circuit(gp, output.clone(), options)
            }
        };
        // Planned only now: most programs never get here, and a plan costs a pass over the
        // whole factor graph.
        let elimination = eliminate::Options {
            max_table: MAX_TABLE.min(options.compile.max_bytes / 8 / 4),
            max_bytes: options.compile.max_bytes,
            deadline: options.compile.deadline,
            interrupt: options.compile.interrupt.clone(),
        };
        let start = Instant::now();
        let prepared = Prepared::new(gp, &elimination);
        self.timings.stages.push(("plan", start.elapsed()));
        let Ok(prepared) = prepared else {
            return fall_back(self);
        };
        let start = Instant::now();
        let result = prepared.marginals(gp, &elimination);
        self.timings.stages.push(("eliminate", start.elapsed()));
        match result {
            Ok(Ok((values, stats))) => {
                let mut answers = answers_from(gp, values, Vec::new(), output, 0, 0);
                answers.eliminated = Some(stats);
                Ok(Exact::Eliminated(answers))
            }
            Ok(Err(d)) => Err(d),
            Err(Refusal::Time(after)) => Err(vec![elimination_timeout(gp, after)]),
            Err(Refusal::Memory(bytes)) => Err(vec![elimination_memory(gp, bytes, options)]),
            // As the compiler says it, so that every front end treats it alike.
            Err(Refusal::Interrupted) => Err(vec![Diagnostic::new(
                ErrorClass::CompilationLimit,
                "tablog::circuit::interrupted",
                "variable elimination was interrupted",
            )]),
            Err(Refusal::Scope(_) | Refusal::TooWide(_)) => fall_back(self),
        }
    }

    fn by_circuit(
        &mut self,
        gp: &GroundProgram,
        output: String,
        options: &RunOptions,
    ) -> Result<Exact, Vec<Diagnostic>> {
        let circuit = self.compile(gp, options)?;
        let answers = self.answers(gp, &circuit, output, options)?;
        Ok(Exact::Circuit(Box::new(circuit), answers))
    }
}

/// The answers of a compiled ground program, sorted by name (see [`Session::answers`]).
pub fn answers(
    gp: &GroundProgram,
    circuit: &Circuit,
    output: String,
    options: &RunOptions,
) -> Result<Answers, Vec<Diagnostic>> {
    let (logs, values, edges_evaluated) = if options.logspace {
        let (logs, edges) = evaluate::log_probabilities_counted(gp, circuit)?;
        let values = logs.iter().map(|l| l.exp()).collect();
        (logs, values, edges)
    } else {
        let (values, edges) = evaluate::probabilities_counted(gp, circuit)?;
        (Vec::new(), values, edges)
    };
    let circuit_nodes = circuit.bdd.size(&circuit.roots());
    Ok(answers_from(
        gp,
        values,
        logs,
        output,
        circuit_nodes,
        edges_evaluated,
    ))
}

/// The answers from each query's probability (and `ln P` in log space, else empty), sorted
/// by name with duplicates removed.
fn answers_from(
    gp: &GroundProgram,
    values: Vec<f64>,
    logs: Vec<f64>,
    output: String,
    circuit_nodes: usize,
    edges_evaluated: u64,
) -> Answers {
    let logspace = !logs.is_empty();
    // (name, answer, ln P): sorted by the printed name, duplicates removed.
    let mut results: Vec<(String, Answer, f64)> = gp
        .queries
        .iter()
        .zip(values)
        .enumerate()
        .map(|(i, (q, v))| {
            let answer = Answer {
                term: q.term.clone(),
                probability: v,
            };
            (q.name(), answer, logs.get(i).copied().unwrap_or(f64::NAN))
        })
        .collect();
    results.sort_by(|a, b| a.0.cmp(&b.0));
    results.dedup_by(|a, b| a.0 == b.0);
    let logs = if logspace {
        results.iter().map(|r| r.2).collect()
    } else {
        Vec::new()
    };
    let results = results.into_iter().map(|(_, a, _)| a).collect();
    Answers {
        results,
        logs,
        output,
        circuit_nodes,
        eliminated: None,
        edges_evaluated,
    }
}

/// The budget error of an elimination that ran out of time (a `CompilationLimit`, so that
/// `tablog prob` falls back to bounds as it does for a compilation).
fn elimination_timeout(gp: &GroundProgram, after: Duration) -> Diagnostic {
    Diagnostic::new(
        ErrorClass::CompilationLimit,
        "tablog::eliminate::time",
        format!(
            "variable elimination ran out of time (`--timeout`) after {:.2} s; ground program: {} atoms and choices",
            after.as_secs_f64(),
            gp.relevant_nodes().len()
        ),
    )
    .help("give it more time with `--timeout`, or ask fewer queries or less evidence")
}

/// The budget error of an elimination whose tables would pass `--max-memory`.
fn elimination_memory(gp: &GroundProgram, bytes: usize, options: &RunOptions) -> Diagnostic {
    Diagnostic::new(
        ErrorClass::CompilationLimit,
        "tablog::eliminate::memory",
        format!(
            "variable elimination exceeds its memory budget of {} MiB (`--max-memory`): its tables would hold {} MiB; ground program: {} atoms and choices",
            options.compile.max_bytes >> 20,
            bytes >> 20,
            gp.relevant_nodes().len()
        ),
    )
    .help("raise `--max-memory`, or ask fewer queries or less evidence")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// A 9×9 grid network with a small node budget: the BDD does not finish within its
    /// attempt, elimination answers, and its answers equal a BDD run's without the budget.
    #[test]
    fn a_wide_grid_network_is_answered_by_elimination() {
        let mut text = String::new();
        let n = 9;
        for i in 0..n {
            for j in 0..n {
                let p = |k: usize| 0.1 + 0.8 * (((i * 31 + j * 17 + k * 7) % 10) as f64) / 10.0;
                match (i, j) {
                    (0, 0) => text.push_str("0.5::x(0,0).\n"),
                    (0, _) | (_, 0) => {
                        let parent = if i == 0 {
                            format!("x(0,{})", j - 1)
                        } else {
                            format!("x({},0)", i - 1)
                        };
                        text.push_str(&format!("{}::x({i},{j}) :- {parent}.\n", p(0)));
                        text.push_str(&format!("{}::x({i},{j}) :- \\+{parent}.\n", p(1)));
                    }
                    _ => {
                        let (u, l) = (format!("x({},{j})", i - 1), format!("x({i},{})", j - 1));
                        for (k, (a, b)) in [("", ""), ("", "\\+"), ("\\+", ""), ("\\+", "\\+")]
                            .iter()
                            .enumerate()
                        {
                            text.push_str(&format!("{}::x({i},{j}) :- {a}{u}, {b}{l}.\n", p(k)));
                        }
                    }
                }
            }
        }
        text.push_str(&format!("query(x({m},{m})).\nquery(x(5,6)).\nevidence(x(0,{m}), true).\nevidence(x({m},0), false).\n", m = n - 1));
        let mut session = Session::new();
        session
            .load_source("grid.pl", &text, Path::new("."))
            .expect("loads");
        let mut options = RunOptions::default();
        let (gp, output) = session.ground(&options).expect("grounds");
        options.compile.max_nodes = 20_000;
        let eliminated = session
            .exact_answers(&gp, output, &options)
            .expect("answers");
        options.compile.max_nodes = RunOptions::default().compile.max_nodes;
        let stats = eliminated.eliminated.expect("answered by elimination");
        assert!(stats.widest_table <= 1 << 20, "{stats:?}");
        // A raised interrupt flag stops it before its first bucket.
        let stopped = eliminate::Options {
            interrupt: Some(std::sync::Arc::new(std::sync::atomic::AtomicBool::new(
                true,
            ))),
            ..eliminate::Options::default()
        };
        assert!(matches!(
            eliminate::marginals(&gp, &stopped),
            Err(Refusal::Interrupted)
        ));
        // Its tables count against the memory budget, over both threads' runs.
        let tight = eliminate::Options {
            max_bytes: 1 << 16,
            ..eliminate::Options::default()
        };
        assert!(matches!(
            eliminate::marginals(&gp, &tight),
            Err(Refusal::Memory(bytes)) if bytes > 1 << 16
        ));
        let circuit = session.compile(&gp, &options).expect("compiles");
        let compiled = session
            .answers(&gp, &circuit, String::new(), &options)
            .expect("evaluates");
        assert!(compiled.eliminated.is_none());
        for (a, b) in eliminated.results.iter().zip(&compiled.results) {
            assert_eq!(a.term, b.term);
            assert!((a.probability - b.probability).abs() < 1e-9, "{a:?} {b:?}");
        }
    }
}
