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
//! 4. [`program`]: one planning step's DTProbLog text for a [`Setting`] (the paper's relational
//!    model or the metric extension) from the camera's reading of the state and of the goal;
//! 5. [`planner`]: goal configurations from the valid concept sequences, the perceive → plan
//!    (`tablog dt`) → execute → re-plan loop scored by the 5 cm test, and each run's strip
//!    (the paper's Fig. 5: concept bands, goal ghosts, misplaced objects marked);
//! 6. [`report`]: the markdown report with the tables; [`sweep`]: many seeds → one summary.
//!
//! A stage uses only the stages before it (and this module's options and errors), so the
//! modules depend on each other one way: affordance ← concepts ← concept_model ← program ←
//! planner ← report ← sweep. Every percept goes through the camera ([`Noise`]).
//!
//! Design choices where the paper is silent are stated in `docs/experiment.md`.

pub mod affordance;
pub mod concept_model;
pub mod concepts;
pub mod planner;
pub mod program;
pub mod report;
pub mod sweep;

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
    /// Which planning model: the paper's relational one or tablog's metric extension.
    pub setting: Setting,
    /// The robot's sensing and acting.
    pub noise: Noise,
    /// Progress lines on stderr.
    pub verbose: bool,
}

/// The planning model of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Setting {
    /// The paper's method as written: postconditions are distributions over the discretised
    /// relation of O1 to O2 (and O2's discretised displacement), rewards only on relations,
    /// bystanders moved through the affordance model's effect distribution.
    Paper,
    /// tablog's extension: the demonstrated metric displacements as postconditions, rewards on
    /// the goal's exact offsets too.
    Metric,
}

impl Setting {
    pub const ALL: [Setting; 2] = [Setting::Paper, Setting::Metric];

    pub fn name(self) -> &'static str {
        match self {
            Setting::Paper => "paper",
            Setting::Metric => "metric",
        }
    }
}

/// How the robot senses and acts: the same in exploration, demonstrations, planning and
/// execution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// σ (cm) of every perceived object centre (the paper's vision: about 1 cm).
    pub perception_cm: f64,
    /// Scale of the arm's execution noise ([`tablog_sim::actions::Noise::scaled`]: 1.0 is
    /// ±1 cm sideways, ±5° of direction, ±10 % speed).
    pub action: f32,
}

impl Default for Noise {
    fn default() -> Self {
        Noise {
            perception_cm: 1.0,
            action: DEFAULT_ACTION_NOISE,
        }
    }
}

impl Noise {
    /// The arm's noise for [`tablog_sim::actions::execute`].
    pub fn arm(&self) -> tablog_sim::actions::Noise {
        tablog_sim::actions::Noise::scaled(self.action)
    }

    /// The reading of the camera identified by `seed`.
    pub fn sensor(&self, seed: u64) -> tablog_sim::perception::SensorNoise {
        tablog_sim::perception::SensorNoise {
            sigma_cm: self.perception_cm,
            seed,
        }
    }
}

/// Default scale of the arm's noise (see `docs/experiment.md`, "Actions whose effects overlap").
pub const DEFAULT_ACTION_NOISE: f32 = 1.0;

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
            setting: Setting::Paper,
            noise: Noise::default(),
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
    pub setting: Setting,
    pub noise: Noise,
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

/// Runs the whole experiment with `options.setting`.
pub fn placement(options: &Options) -> Result<Results, ExperimentError> {
    let mut all = placement_all(options, &[options.setting])?;
    Ok(all.pop().expect("one setting, one result"))
}

/// Runs the experiment once up to the concept models, then plans with each setting on them.
pub fn placement_all(
    options: &Options,
    settings: &[Setting],
) -> Result<Vec<Results>, ExperimentError> {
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
    let (train, test) = affordance::explore(
        options.seed,
        options.train_trials,
        options.test_trials,
        &options.noise,
    )?;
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

    let demonstrations = concepts::demonstrate_all(options.seed, options.demos, &options.noise)?;
    lap("demonstrations", &mut stage_times);
    spinner.say("experiment: recognising the basic actions");
    let recognition = demonstrations
        .iter()
        .map(|d| concepts::recognise(&model, d, accuracy.error_rate()))
        .collect::<Result<Vec<_>, _>>()?;
    lap("recognition", &mut stage_times);
    let concept_models: Vec<concept_model::ConceptModel> = demonstrations
        .iter()
        .zip(&recognition)
        .map(|(d, r)| {
            concept_model::ConceptModel::from_demonstrations(d, r, options.noise.perception_cm)
        })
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
    let interactions = affordance::interactions(&model, &train, options.noise.perception_cm)?;
    lap("interactions", &mut stage_times);
    let mut all = Vec::new();
    for &setting in settings {
        let started = Instant::now();
        let planner = planner::Planner {
            models: &concept_models,
            interactions: &interactions,
            setting,
            noise: options.noise,
        };
        let evaluation = planner::evaluate(&planner, options, &options.horizons)?;
        let mut times = stage_times.clone();
        times.push(("goals and planning", started.elapsed()));
        all.push(Results {
            options_seed: options.seed,
            setting,
            noise: options.noise,
            model: model.clone(),
            accuracy: accuracy.clone(),
            demonstrations: demonstrations.clone(),
            recognition: recognition.clone(),
            concept_models: concept_models.clone(),
            interactions: interactions.clone(),
            evaluation,
            stage_times: times,
        });
    }
    Ok(all)
}
