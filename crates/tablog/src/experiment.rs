//! The paper's experiment end to end (`tablog experiment placement`): seed → exploration →
//! learned affordance model → demonstrations → recognised basic actions → concept models →
//! DTProbLog planning on the simulated tabletop → Table I and a markdown report.
//!
//! Stages, one module each, every one a pure function of the seed:
//! 1. [`affordance`]: random two-object trials in the simulator, `tablog lfi` on the template
//!    `examples/affordance_model.pl`, accuracy of argmax_A P(A | O, E) on held-out trials, and the
//!    model's view of bystanders ([`affordance::Interactions`]) for the planner;
//! 2. [`concepts`]: the five concepts, their scripted demonstrations (the demonstrator's actions
//!    are hidden from the recogniser), and recognition of each step's basic action by
//!    argmax_A Π_i P(A | O_t^i, E_t^i);
//! 3. [`concept_model`]: preconditions (properties equal over the demonstrations) and
//!    postconditions (their effects' distribution) written as ProbLog rules with a sequence
//!    number, and the planning program of one step (decisions `?::nextTo(o3,o1,1)`, rewards);
//! 4. [`planner`]: goal configurations from the valid concept sequences, and the
//!    perceive → plan (`tablog dt`) → execute → re-plan loop scored by the 5 cm test;
//! 5. [`report`]: the markdown report with the tables.
//!
//! A stage uses only the stages before it (and this module's options and errors), so the
//! modules depend on each other one way: affordance ← concepts ← concept_model ← planner ←
//! report.
//!
//! Design choices where the paper is silent are stated in `docs/experiment.md`.

pub mod affordance;
pub mod concept_model;
pub mod concepts;
pub mod planner;
pub mod report;

use std::path::PathBuf;
use std::time::{Duration, Instant};
use tablog_core::diagnostics::{self, Diagnostic};
use tablog_core::source::SourceMap;
use tablog_sim::SimError;

/// Options of one experiment run.
#[derive(Clone, Debug)]
pub struct Options {
    pub seed: u64,
    /// Exploration trials used for learning, and held out for the accuracy test.
    pub train_trials: usize,
    pub test_trials: usize,
    /// Demonstrations per concept (the paper's N).
    pub demos: usize,
    /// Goal configurations to make: each valid concept sequence is executed in turn (with
    /// new random shapes) until there are this many (the paper: 10 sequences twice, 20).
    pub goals: usize,
    /// Upper bound on the concepts of one planned run.
    pub max_plan: usize,
    /// Lookahead of the planner, in concepts; each is evaluated on every goal (1 is the
    /// paper's planner).
    pub horizons: Vec<usize>,
    /// Where to write one SVG strip per run (the paper's Fig. 5).
    pub render: Option<PathBuf>,
    /// Where to write every planning program (`run_01_h2_step1_lookahead2.pl`), for `tablog dt`.
    pub plans: Option<PathBuf>,
    /// Progress lines on stderr.
    pub verbose: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            seed: 1,
            train_trials: 1500,
            test_trials: 500,
            demos: 5,
            goals: 20,
            max_plan: 5,
            horizons: vec![1, 2],
            render: None,
            plans: None,
            verbose: false,
        }
    }
}

/// Why the experiment stopped.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    #[error("simulation failed in {stage}: {error}")]
    Sim {
        stage: &'static str,
        error: SimError,
    },
    #[error("inference failed in {stage}:\n{message}")]
    Inference {
        stage: &'static str,
        message: String,
    },
    #[error("{0}")]
    Io(String),
}

impl ExperimentError {
    pub fn inference(
        stage: &'static str,
        sources: &SourceMap,
        diags: &[Diagnostic],
    ) -> ExperimentError {
        ExperimentError::Inference {
            stage,
            message: diagnostics::render(diags, sources, false),
        }
    }

    pub fn sim(stage: &'static str) -> impl FnOnce(SimError) -> ExperimentError {
        move |error| ExperimentError::Sim { stage, error }
    }
}

/// Run options of every inference the experiment makes: one variable order, so that a seed
/// gives the same numbers, and the same decisions, on every run.
pub fn reproducible() -> tablog_core::session::RunOptions {
    let mut options = tablog_core::session::RunOptions::default();
    options.compile.reproducible = true;
    options
}

/// Everything the experiment measured, for the report.
#[derive(Clone, Debug)]
pub struct Results {
    pub options_seed: u64,
    pub model: affordance::Model,
    pub accuracy: affordance::Accuracy,
    pub demonstrations: Vec<concepts::Demonstrations>,
    pub recognition: Vec<concepts::Recognition>,
    pub concept_models: Vec<concept_model::ConceptModel>,
    pub interactions: affordance::Interactions,
    pub evaluation: planner::Evaluation,
    pub stage_times: Vec<(&'static str, Duration)>,
}

fn progress(options: &Options, line: &str) {
    if options.verbose {
        eprintln!("[experiment] {line}");
    }
}

/// Runs the whole experiment.
pub fn placement(options: &Options) -> Result<Results, ExperimentError> {
    let mut stage_times = Vec::new();
    let mut clock = Instant::now();
    let mut lap = |name: &'static str, times: &mut Vec<(&'static str, Duration)>| {
        times.push((name, clock.elapsed()));
        clock = Instant::now();
    };

    // At a terminal without -v, one line says which stage runs.
    let spinner = crate::progress::Spinner::new("experiment: exploring", options.verbose);
    progress(
        options,
        &format!(
            "exploring {} + {} two-object trials",
            options.train_trials, options.test_trials
        ),
    );
    let (train, test) =
        affordance::explore(options.seed, options.train_trials, options.test_trials)?;
    lap("exploration", &mut stage_times);
    spinner.say("experiment: learning the affordance model (lfi)");
    let model = affordance::learn(&train, options.seed)?;
    lap("learning (lfi)", &mut stage_times);
    spinner.say("experiment: predicting held-out actions");
    let accuracy = affordance::accuracy(&model, &test)?;
    lap("accuracy test", &mut stage_times);
    spinner.say("experiment: demonstrating the concepts");
    progress(
        options,
        &format!(
            "affordance model: {}/{} held-out actions predicted",
            accuracy.correct, accuracy.total
        ),
    );

    let demonstrations = concepts::demonstrate_all(options.seed, options.demos)?;
    lap("demonstrations", &mut stage_times);
    spinner.say("experiment: recognising the basic actions");
    let recognition = demonstrations
        .iter()
        .map(|d| concepts::recognise(&model, d))
        .collect::<Result<Vec<_>, _>>()?;
    lap("recognition", &mut stage_times);
    let concept_models: Vec<concept_model::ConceptModel> = demonstrations
        .iter()
        .zip(&recognition)
        .map(|(d, r)| concept_model::ConceptModel::from_demonstrations(d, r))
        .collect();
    progress(
        options,
        &format!(
            "recognised {}/{} basic actions",
            recognition.iter().map(|r| r.correct()).sum::<usize>(),
            recognition.iter().map(|r| r.steps.len()).sum::<usize>()
        ),
    );

    spinner.say("experiment: planning the goals");
    let interactions = affordance::interactions(&model, &train)?;
    let evaluation = planner::evaluate(&concept_models, &interactions, options, &options.horizons)?;
    lap("goals and planning", &mut stage_times);
    Ok(Results {
        options_seed: options.seed,
        model,
        accuracy,
        demonstrations,
        recognition,
        concept_models,
        interactions,
        evaluation,
        stage_times,
    })
}
