//! `tablog._native.Model`: one loaded program and its budgets → every inference task, with
//! the compiled circuits of recent `probabilities()` calls kept for the next call.
//!
//! The program is parsed and lowered once, when it is loaded or a clause is added
//! ([`Model::add_source`], transactional as in the REPL). A task with queries or evidence given
//! as arguments runs on a copy of the session with those facts added (and, for queries, the
//! program's own `query/1` facts dropped). `probabilities()` keeps the ground program and
//! circuit of its last few argument sets: asked again with the same arguments and no change
//! to the program since, only the evaluation sweep runs.

use crate::convert::{literals_to_py, raise, term_to_py};
use crate::run::interruptible;
use crate::tabletop;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;
use tablog_core::circuit::Circuit;
use tablog_core::diagnostics::Diagnostic;
use tablog_core::ground::ground_program::GroundProgram;
use tablog_core::ir::symbol::sym;
use tablog_core::ir::term::PredKey;
use tablog_core::session::{DtSearch, MapMode, RunOptions};
use tablog_core::source::FileId;
use tablog_core::Session;

/// How many argument sets of `probabilities()` keep their circuits.
const KEPT_CIRCUITS: usize = 8;

/// What a kept circuit answers: the program's version and the call's arguments.
#[derive(Clone, PartialEq, Eq)]
struct Key {
    generation: u64,
    queries: Option<Vec<String>>,
    evidence: Evidence,
}

/// Evidence given as arguments: atoms and values, and whether they replace the program's own
/// (ProbLog's `evaluate(evidence=...)`) or add to it.
#[derive(Clone, Default, PartialEq, Eq)]
struct Evidence {
    atoms: Vec<(String, bool)>,
    replace: bool,
}

impl Evidence {
    fn added(atoms: Vec<(String, bool)>) -> Evidence {
        Evidence {
            atoms,
            replace: false,
        }
    }
}

struct Kept {
    key: Key,
    gp: GroundProgram,
    circuit: Circuit<'static>,
    output: String,
}

/// A loaded ProbLog program (the Python class `tablog.Model` wraps it).
#[pyclass(module = "tablog._native", name = "Model")]
pub struct Model {
    session: Session,
    /// The first source loaded (the model `learn` rewrites), if any.
    model_file: Option<FileId>,
    /// Bumped on every change of the program (kept circuits of older versions are stale).
    generation: u64,
    kept: Vec<Kept>,
    /// Seconds for grounding and compilation together, per run.
    timeout: f64,
    /// Bytes for the process while grounding and for the circuits while compiling.
    max_memory: usize,
    /// Raised by Ctrl-C while a run is going (see [`crate::run`]).
    interrupt: Arc<AtomicBool>,
    /// Counter of argument sources (`<arguments N>`).
    sources_made: usize,
    /// Tabletop actions executed so far (`act`): every run replays them first.
    actions: Vec<String>,
}

impl Model {
    fn empty(timeout: f64, max_memory_mib: Option<usize>) -> PyResult<Model> {
        if !(timeout.is_finite() && timeout > 0.0) {
            return Err(PyValueError::new_err(format!(
                "timeout must be a finite number of seconds above 0, not {timeout}"
            )));
        }
        Ok(Model {
            session: tablog::session(),
            model_file: None,
            generation: 0,
            kept: Vec::new(),
            timeout,
            max_memory: max_memory_mib
                .map_or_else(tablog::default_memory_budget, |m| m.saturating_mul(1 << 20)),
            interrupt: Arc::new(AtomicBool::new(false)),
            sources_made: 0,
            actions: Vec::new(),
        })
    }

    /// The options of a run starting now.
    fn options(&self) -> RunOptions {
        let mut options = RunOptions::budgeted(Instant::now(), self.timeout, self.max_memory);
        options.compile.interrupt = Some(self.interrupt.clone());
        options
    }

    /// The session a task runs on: the program itself, or a copy with the queries and the
    /// evidence given as arguments.
    fn derived(
        &mut self,
        queries: &Option<Vec<String>>,
        evidence: &Evidence,
    ) -> Result<Session, Vec<Diagnostic>> {
        let mut session = self.session.clone();
        tablog::repl::actions_first(&mut session, &self.actions)?;
        if queries.is_none() && evidence.atoms.is_empty() && !evidence.replace {
            return Ok(session);
        }
        if evidence.replace {
            for arity in [1, 2] {
                session.program.preds.remove(&PredKey {
                    name: sym::EVIDENCE,
                    arity,
                });
            }
        }
        let mut text = String::new();
        if let Some(queries) = queries {
            session.program.preds.remove(&PredKey {
                name: sym::QUERY,
                arity: 1,
            });
            for q in queries {
                text.push_str(&format!("query({q}).\n"));
            }
        }
        for (atom, value) in &evidence.atoms {
            text.push_str(&format!("evidence({atom}, {value}).\n"));
        }
        self.sources_made += 1;
        let name = format!("<arguments {}>", self.sources_made);
        session.load_source(&name, &text, Path::new("."))?;
        Ok(session)
    }

    /// Runs `task` on the derived session on a worker thread (Ctrl-C stops it); a failure
    /// becomes the exception of its ProbLog class.
    fn run<T: Send>(
        &mut self,
        py: Python<'_>,
        queries: &Option<Vec<String>>,
        evidence: &Evidence,
        task: impl FnOnce(&mut Session, &RunOptions) -> Result<T, Vec<Diagnostic>> + Send,
    ) -> PyResult<(T, Session)> {
        let mut session = match self.derived(queries, evidence) {
            Ok(s) => s,
            Err(diags) => {
                let sources = self.session.sources.clone();
                return Err(raise(py, &sources, &diags));
            }
        };
        let options = self.options();
        let flag = self.interrupt.clone();
        let outcome = interruptible(py, &flag, || {
            let result = task(&mut session, &options);
            (result, session)
        })?;
        match outcome {
            (Ok(value), session) => Ok((value, session)),
            (Err(diags), session) => Err(raise(py, &session.sources, &diags)),
        }
    }

    /// Makes `copy` (the session with a source `file` loaded) the model's program; the kept
    /// circuits are stale. Returns the number of clauses.
    fn commit(&mut self, copy: Session, file: FileId) -> usize {
        self.session = copy;
        self.model_file.get_or_insert(file);
        self.changed();
        self.session.program.clauses.len()
    }

    /// The program or the actions changed: a new version, no kept circuit.
    fn changed(&mut self) {
        self.generation += 1;
        self.kept.clear();
    }

    fn kept(&self, key: &Key) -> Option<&Kept> {
        self.kept.iter().find(|k| &k.key == key)
    }
}

/// `(term, probability)` pairs as a Python list.
fn answers_to_py<'py>(
    py: Python<'py>,
    answers: &[tablog_core::session::Answer],
) -> PyResult<Bound<'py, PyList>> {
    let items: Vec<Bound<'py, PyAny>> = answers
        .iter()
        .map(|a| {
            Ok(PyTuple::new(
                py,
                [
                    term_to_py(py, &a.term)?,
                    a.probability.into_pyobject(py)?.into_any(),
                ],
            )?
            .into_any())
        })
        .collect::<PyResult<_>>()?;
    PyList::new(py, items)
}

#[pymethods]
impl Model {
    /// An empty model.
    #[new]
    #[pyo3(signature = (timeout = 300.0, max_memory = None))]
    fn new(timeout: f64, max_memory: Option<usize>) -> PyResult<Model> {
        Model::empty(timeout, max_memory)
    }

    /// Adds a program text as a new source named `name`; on any error nothing is added.
    /// Returns the number of clauses the program has afterwards.
    #[pyo3(signature = (text, name, directory = None))]
    fn add_source(
        &mut self,
        py: Python<'_>,
        text: &str,
        name: &str,
        directory: Option<PathBuf>,
    ) -> PyResult<usize> {
        let mut copy = self.session.clone();
        let file = FileId(copy.sources.len() as u32);
        let dir = directory.unwrap_or_else(|| PathBuf::from("."));
        if let Err(diags) = copy.load_source(name, text, &dir) {
            return Err(raise(py, &copy.sources, &diags));
        }
        Ok(self.commit(copy, file))
    }

    /// Reads and adds a program file (through the same loader as the CLI).
    fn add_file(&mut self, py: Python<'_>, path: PathBuf) -> PyResult<usize> {
        let mut copy = self.session.clone();
        let file = FileId(copy.sources.len() as u32);
        if let Err(diags) = copy.load_file(&path) {
            return Err(raise(py, &copy.sources, &diags));
        }
        Ok(self.commit(copy, file))
    }

    /// Drops the kept circuits (to free their memory; the next call runs afresh).
    fn forget(&mut self) {
        self.kept.clear();
    }

    /// Seconds for grounding and compiling together, per run.
    #[getter]
    fn timeout(&self) -> f64 {
        self.timeout
    }

    #[setter]
    fn set_timeout(&mut self, seconds: f64) -> PyResult<()> {
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(PyValueError::new_err(format!(
                "timeout must be a finite number of seconds above 0, not {seconds}"
            )));
        }
        self.timeout = seconds;
        Ok(())
    }

    /// `[(term, probability)]` of the queries given the evidence, sorted as the CLI prints them.
    /// With `replace_evidence`, the given evidence replaces the program's own.
    #[pyo3(signature = (queries = None, evidence = Vec::new(), replace_evidence = false))]
    fn probabilities<'py>(
        &mut self,
        py: Python<'py>,
        queries: Option<Vec<String>>,
        evidence: Vec<(String, bool)>,
        replace_evidence: bool,
    ) -> PyResult<Bound<'py, PyList>> {
        let evidence = Evidence {
            atoms: evidence,
            replace: replace_evidence,
        };
        let key = Key {
            generation: self.generation,
            queries: queries.clone(),
            evidence: evidence.clone(),
        };
        if let Some(kept) = self.kept(&key) {
            let options = self.options();
            let answers = tablog_core::session::answers(
                &kept.gp,
                &kept.circuit,
                kept.output.clone(),
                &options,
            );
            return match answers {
                Ok(a) => answers_to_py(py, &a.results),
                Err(diags) => Err(raise(py, &self.session.sources, &diags)),
            };
        }
        let (((gp, circuit, output), answers), _) = self.run(py, &queries, &evidence, |s, o| {
            let (gp, output) = s.ground(o)?;
            let circuit = s.compile(&gp, o)?;
            let answers = s.answers(&gp, &circuit, output.clone(), o)?;
            Ok(((gp, circuit, output), answers))
        })?;
        let list = answers_to_py(py, &answers.results)?;
        if self.kept.len() == KEPT_CIRCUITS {
            self.kept.remove(0);
        }
        self.kept.push(Kept {
            key,
            gp,
            circuit,
            output,
        });
        Ok(list)
    }

    /// DTProbLog: `(choices [(decision, value)], expected utility, exact)`.
    #[pyo3(signature = (search = "exact", evidence = Vec::new()))]
    fn decide<'py>(
        &mut self,
        py: Python<'py>,
        search: &str,
        evidence: Vec<(String, bool)>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let search = match search {
            "exact" | "exhaustive" => DtSearch::Exact,
            "local" => DtSearch::Local,
            other => {
                return Err(PyValueError::new_err(format!(
                    "search must be \"exact\" or \"local\", not {other:?}"
                )))
            }
        };
        let ((strategy, _), _) = self.run(py, &None, &Evidence::added(evidence), |s, o| {
            s.decide(o, search)
        })?;
        PyTuple::new(
            py,
            [
                literals_to_py(py, &strategy.choices)?,
                strategy.score.into_pyobject(py)?.into_any(),
                strategy.exact.into_pyobject(py)?.to_owned().into_any(),
                strategy.upper_bound.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// Anytime bounds (`tablog prob --bounds`): `([(term, lower, upper)], exact, note)`; exact
    /// when the compilation finished in `exact_share` of the time budget, else `note` says
    /// why it stopped and how far the search got.
    #[pyo3(signature = (queries = None, evidence = Vec::new(), gap = 1e-3, exact_share = 0.5))]
    fn bounds<'py>(
        &mut self,
        py: Python<'py>,
        queries: Option<Vec<String>>,
        evidence: Vec<(String, bool)>,
        gap: f64,
        exact_share: f64,
    ) -> PyResult<Bound<'py, PyTuple>> {
        if !(0.0..=1.0).contains(&gap) || !(0.0..=1.0).contains(&exact_share) {
            return Err(PyValueError::new_err(
                "gap and exact_share must be numbers from 0 to 1",
            ));
        }
        let search = tablog_core::bounds::BoundsOptions {
            gap,
            ..Default::default()
        };
        let (outcome, _) = self.run(py, &queries, &Evidence::added(evidence), |s, o| {
            s.probabilities_or_bounds(o, &search, exact_share)
        })?;
        let note = tablog::output::outcome_note(&outcome);
        let exact = outcome.is_exact();
        let rows: Vec<Bound<'py, PyAny>> = outcome
            .bounds()
            .iter()
            .map(|b| {
                Ok(PyTuple::new(
                    py,
                    [
                        term_to_py(py, &b.term)?,
                        b.lower.into_pyobject(py)?.into_any(),
                        b.upper.into_pyobject(py)?.into_any(),
                    ],
                )?
                .into_any())
            })
            .collect::<PyResult<_>>()?;
        PyTuple::new(
            py,
            [
                PyList::new(py, rows)?.into_any(),
                exact.into_pyobject(py)?.to_owned().into_any(),
                note.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// Estimates from `n` samples (`tablog sample --estimate`): `[(term, p, std_error,
    /// lower, upper)]`, the interval at 95%, by `method` ("rejection", "likelihood", "mh").
    #[pyo3(signature = (n, seed = 0, queries = None, evidence = Vec::new(), method = "rejection", burn_in = 1000))]
    #[allow(clippy::too_many_arguments)]
    fn estimate<'py>(
        &mut self,
        py: Python<'py>,
        n: usize,
        seed: u64,
        queries: Option<Vec<String>>,
        evidence: Vec<(String, bool)>,
        method: &str,
        burn_in: usize,
    ) -> PyResult<Bound<'py, PyList>> {
        let sampling = tablog_core::sample::SampleOptions {
            samples: n,
            seed,
            method: sample_method(method)?,
            burn_in,
            ..Default::default()
        };
        let ((samples, _, _), _) = self.run(py, &queries, &Evidence::added(evidence), |s, o| {
            s.sample(o, &sampling)
        })?;
        let rows: Vec<Bound<'py, PyAny>> = samples
            .estimates_with_errors()
            .iter()
            .map(|e| {
                Ok(PyTuple::new(
                    py,
                    [
                        term_to_py(py, &e.answer.term)?,
                        e.answer.probability.into_pyobject(py)?.into_any(),
                        e.std_error.into_pyobject(py)?.into_any(),
                        e.interval.0.into_pyobject(py)?.into_any(),
                        e.interval.1.into_pyobject(py)?.into_any(),
                    ],
                )?
                .into_any())
            })
            .collect::<PyResult<_>>()?;
        PyList::new(py, rows)
    }

    /// MAP: `(assignment [(query atom, value)], score)`; `marginal` as `problog map`.
    #[pyo3(signature = (marginal = false, evidence = Vec::new()))]
    fn map<'py>(
        &mut self,
        py: Python<'py>,
        marginal: bool,
        evidence: Vec<(String, bool)>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let mode = if marginal {
            MapMode::Marginal
        } else {
            MapMode::Joint
        };
        let ((strategy, _), _) =
            self.run(py, &None, &Evidence::added(evidence), |s, o| s.map(o, mode))?;
        PyTuple::new(
            py,
            [
                literals_to_py(py, &strategy.choices)?,
                strategy.score.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// MPE: `(queries [(atom, value)], choices [(fact, value)], log probability)`.
    #[pyo3(signature = (evidence = Vec::new()))]
    fn mpe<'py>(
        &mut self,
        py: Python<'py>,
        evidence: Vec<(String, bool)>,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let ((mpe, _), _) = self.run(py, &None, &Evidence::added(evidence), |s, o| s.mpe(o))?;
        PyTuple::new(
            py,
            [
                literals_to_py(py, &mpe.queries)?,
                literals_to_py(py, &mpe.choices)?,
                mpe.log_probability.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// Forward sampling given the evidence: `(query terms, worlds [(values, probability)],
    /// accepted, rejected)`; a world's values follow the query terms.
    #[pyo3(signature = (n, seed = 0, queries = None, evidence = Vec::new(), method = "rejection", burn_in = 1000))]
    #[allow(clippy::too_many_arguments)]
    fn sample<'py>(
        &mut self,
        py: Python<'py>,
        n: usize,
        seed: u64,
        queries: Option<Vec<String>>,
        evidence: Vec<(String, bool)>,
        method: &str,
        burn_in: usize,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let method = sample_method(method)?;
        if method == tablog_core::sample::Method::Likelihood {
            return Err(PyValueError::new_err(
                "likelihood weighting gives weighted worlds: use estimate(method=\"likelihood\")",
            ));
        }
        let sampling = tablog_core::sample::SampleOptions {
            samples: n,
            seed,
            method,
            burn_in,
            keep_worlds: true,
            ..Default::default()
        };
        let ((samples, _, _), _) = self.run(py, &queries, &Evidence::added(evidence), |s, o| {
            s.sample(o, &sampling)
        })?;
        let terms: Vec<Bound<'py, PyAny>> = samples
            .queries
            .iter()
            .map(|t| term_to_py(py, t))
            .collect::<PyResult<_>>()?;
        let worlds: Vec<Bound<'py, PyAny>> = samples
            .worlds
            .iter()
            .map(|w| {
                Ok(PyTuple::new(
                    py,
                    [
                        PyList::new(py, &w.queries)?.into_any(),
                        w.probability.into_pyobject(py)?.into_any(),
                    ],
                )?
                .into_any())
            })
            .collect::<PyResult<_>>()?;
        PyTuple::new(
            py,
            [
                PyList::new(py, terms)?.into_any(),
                PyList::new(py, worlds)?.into_any(),
                samples.accepted.into_pyobject(py)?.into_any(),
                samples.rejected.into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// The proofs of each query: `[(term, proofs or None, certain, P(q), P(q | e) or None)]`,
    /// a proof being `(literals, probability, added)`.
    #[pyo3(signature = (queries = None, evidence = Vec::new()))]
    fn explain<'py>(
        &mut self,
        py: Python<'py>,
        queries: Option<Vec<String>>,
        evidence: Vec<(String, bool)>,
    ) -> PyResult<Bound<'py, PyList>> {
        let ((explained, _), _) = self.run(py, &queries, &Evidence::added(evidence), |s, o| {
            s.explain(o)
        })?;
        let items: Vec<Bound<'py, PyAny>> = explained
            .iter()
            .map(|q| {
                let proofs = match &q.proofs {
                    None => py.None().into_bound(py),
                    Some(list) => {
                        let proofs: Vec<Bound<'py, PyAny>> = list
                            .iter()
                            .map(|p| {
                                Ok(PyTuple::new(
                                    py,
                                    [
                                        literals_to_py(py, &p.literals)?,
                                        p.probability.into_pyobject(py)?.into_any(),
                                        p.added.into_pyobject(py)?.into_any(),
                                    ],
                                )?
                                .into_any())
                            })
                            .collect::<PyResult<_>>()?;
                        PyList::new(py, proofs)?.into_any()
                    }
                };
                Ok(PyTuple::new(
                    py,
                    [
                        term_to_py(py, &q.term)?,
                        proofs,
                        q.certain.into_pyobject(py)?.to_owned().into_any(),
                        q.probability.into_pyobject(py)?.into_any(),
                        q.conditional.into_pyobject(py)?.into_any(),
                    ],
                )?
                .into_any())
            })
            .collect::<PyResult<_>>()?;
        PyList::new(py, items)
    }

    /// Learning from interpretations (`problog lfi`): the examples are `.ev` text (or CSV
    /// with `csv`). Returns `(parameters [(name, value)], log likelihood, iterations, learned
    /// program text, skipped example numbers)`.
    #[pyo3(signature = (examples, csv = false, max_iter = 10_000, min_improv = 1e-10, seed = 0, normalize = true))]
    #[allow(clippy::too_many_arguments)]
    fn learn<'py>(
        &mut self,
        py: Python<'py>,
        examples: &str,
        csv: bool,
        max_iter: usize,
        min_improv: f64,
        seed: u64,
        normalize: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let Some(model_file) = self.model_file else {
            return Err(PyValueError::new_err("the model has no program to learn"));
        };
        let mut session = self.session.clone();
        let parsed = if csv {
            tablog_core::lfi::examples::parse_csv("<examples>", examples, &mut session.sources)
        } else {
            tablog_core::lfi::examples::parse_ev("<examples>", examples, &mut session.sources)
        };
        let examples = parsed.map_err(|d| raise(py, &session.sources, &d))?;
        let base = self.options();
        let options = tablog_core::lfi::LfiOptions {
            max_iter,
            min_improv,
            seed,
            normalize,
            ground: base.ground.clone(),
            compile: base.compile.clone(),
            progress: None,
        };
        let flag = self.interrupt.clone();
        let learned = interruptible(py, &flag, || {
            tablog_core::lfi::learn(&session, model_file, &examples, &options)
        })?
        .map_err(|d| raise(py, &session.sources, &d))?;
        let text = tablog_core::lfi::model_text::learned_program(
            &session.sources.get(model_file).text,
            model_file,
            &learned,
        );
        let params: Vec<(String, f64)> = learned.named();
        PyTuple::new(
            py,
            [
                params.into_pyobject(py)?.into_any(),
                learned.log_likelihood.into_pyobject(py)?.into_any(),
                learned.iterations.into_pyobject(py)?.into_any(),
                text.into_pyobject(py)?.into_any(),
                learned
                    .ignored_examples
                    .clone()
                    .into_pyobject(py)?
                    .into_any(),
            ],
        )
    }

    /// The program's own ground evidence: `[(atom, value)]` in the order grounding met it.
    fn evidence<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let (gp, _) = self.run(py, &None, &Evidence::default(), |s, o| s.ground(o))?;
        let literals: Vec<tablog_core::term::Literal> =
            gp.0.evidence
                .iter()
                .map(|(t, v)| tablog_core::term::Literal {
                    term: t.term.clone(),
                    value: *v,
                })
                .collect();
        literals_to_py(py, &literals)
    }

    /// Executes a tabletop action on the world after the earlier ones; later runs see its
    /// effects. Returns the step as a dictionary (see `tabletop::step_to_py`).
    fn act<'py>(&mut self, py: Python<'py>, action: &str) -> PyResult<Bound<'py, PyDict>> {
        let text = action.trim().trim_end_matches('.').trim().to_string();
        if let Err(d) = tabletop::parse_action(&text) {
            return Err(raise(py, &self.session.sources, &d));
        }
        let mut actions = self.actions.clone();
        actions.push(text);
        let timeline = tabletop::replay(&self.session, &actions)
            .map_err(|d| raise(py, &self.session.sources, &d))?;
        let step = tabletop::step_to_py(py, &timeline, &actions, actions.len())?;
        self.actions = actions;
        self.changed();
        Ok(step)
    }

    /// Takes back the last action (if any); returns it.
    fn undo(&mut self) -> Option<String> {
        let last = self.actions.pop();
        if last.is_some() {
            self.changed();
        }
        last
    }

    /// The actions executed so far.
    #[getter]
    fn actions(&self) -> Vec<String> {
        self.actions.clone()
    }

    /// The perceived state after step `step` (0: the scene; default: now), and every step.
    #[pyo3(signature = (step = None))]
    fn scene<'py>(&self, py: Python<'py>, step: Option<usize>) -> PyResult<Bound<'py, PyDict>> {
        let mut timeline = tabletop::replay(&self.session, &self.actions)
            .map_err(|d| raise(py, &self.session.sources, &d))?;
        let i = step.unwrap_or(self.actions.len());
        if i > self.actions.len() {
            return Err(PyValueError::new_err(format!(
                "step {i} does not exist: {} actions were executed",
                self.actions.len()
            )));
        }
        let out = tabletop::state_to_py(py, &mut timeline, i)?;
        let steps = PyList::empty(py);
        for k in 1..=self.actions.len() {
            steps.append(tabletop::step_to_py(py, &timeline, &self.actions, k)?)?;
        }
        out.set_item("steps", steps)?;
        Ok(out)
    }

    /// The scene and every action so far as SVG, one frame per step (`last_only`: the last
    /// frame alone).
    #[pyo3(signature = (last_only = false))]
    fn scene_svg(&self, py: Python<'_>, last_only: bool) -> PyResult<String> {
        let timeline = tabletop::replay(&self.session, &self.actions)
            .map_err(|d| raise(py, &self.session.sources, &d))?;
        Ok(tabletop::svg(&timeline, last_only))
    }

    /// The names of the predicates the program defines, as `name/arity` (for completion and
    /// `repr`).
    fn predicates(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .session
            .program
            .preds
            .keys()
            .map(|k| format!("{}/{}", self.session.program.interner.name(k.name), k.arity))
            .collect();
        names.sort();
        names
    }
}

/// A sampling method by its name.
fn sample_method(name: &str) -> PyResult<tablog_core::sample::Method> {
    use tablog_core::sample::Method;
    match name {
        "rejection" => Ok(Method::Rejection),
        "likelihood" => Ok(Method::Likelihood),
        "mh" => Ok(Method::MetropolisHastings),
        other => Err(PyValueError::new_err(format!(
            "method must be \"rejection\", \"likelihood\" or \"mh\", not {other:?}"
        ))),
    }
}
