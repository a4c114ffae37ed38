//! The command line's grammar: the subcommands, their flags and the parsers of their values
//! (clap derive). `main.rs` runs them.

use clap::{Parser, Subcommand, ValueEnum};
use std::io::IsTerminal;
use std::path::PathBuf;
use tablog_core::session::RunOptions;

#[derive(Parser)]
#[command(
    name = "tablog",
    version,
    about = "Exact ProbLog inference: parser → grounder → arithmetic circuit"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    /// Confine every file the program reads (`consult/1`, `csv_load/2`, databases, example
    /// files) to this folder.
    #[arg(long, global = true, value_name = "DIR")]
    pub sandbox: Option<std::path::PathBuf>,
    /// The largest file that may be read, in MiB.
    #[arg(long, global = true, value_name = "MIB",
          default_value_t = tablog_core::loader::DEFAULT_MAX_FILE_BYTES >> 20)]
    pub max_file_size: u64,
    /// An argument for the model, which `cmd_args(L)` gives as a list of atoms (ProbLog's
    /// `-a`; repeat it for several).
    #[arg(short = 'a', long = "arg", global = true, value_name = "ARG")]
    pub model_args: Vec<String>,
    /// A folder searched for `:- use_module(library(NAME)).` as `DIR/NAME.pl` (ProbLog's
    /// `-L`; repeat it for several).
    #[arg(short = 'L', long = "library", global = true, value_name = "DIR")]
    pub library_dirs: Vec<PathBuf>,
    /// The most threads to use at once: the compiler's race (1: its orders take turns) and
    /// the parallel stages of `explore` and `experiment` [default: `TABLOG_THREADS`, else
    /// every core].
    #[arg(short = 'j', long = "jobs", global = true, value_name = "N", value_parser = thread_count)]
    pub jobs: Option<usize>,
}

#[derive(Subcommand)]
pub enum Command {
    /// Marginal probability of every query given the evidence (the default command).
    Prob(ProbArgs),
    /// DTProbLog: the strategy (values of the `?::` decisions) of maximum expected utility.
    Dt(DtArgs),
    /// MAP: the most probable assignment of the query facts given the evidence.
    Map(MapArgs),
    /// MPE: the most probable world given the evidence, and its probability.
    Mpe(MpeArgs),
    /// Forward sampling of possible worlds given the evidence (by rejection).
    Sample(SampleArgs),
    /// The proofs of every query, with their probabilities.
    Explain(CommonArgs),
    /// The ground program relevant to the queries, evidence and utilities (ProbLog's
    /// `ground`): a ProbLog program that gives the same answers, a Graphviz graph, or a
    /// weighted CNF.
    Ground(GroundArgs),
    /// The ground program as a Bayesian network (ProbLog's `bn`): Hugin `.net`, GeNIe
    /// `.xdsl`, UAI 2008 or DOT, for acyclic programs.
    Bn(BnArgs),
    /// Learning from interpretations: learn the `t(...)::` parameters from examples.
    Lfi(LfiArgs),
    /// Simulate robot actions on a tabletop scene and draw them.
    Sim(SimArgs),
    /// Record random two-object interactions as CSV (data for learning affordances).
    ///
    /// One row per trial: `trial` (its number), then 1/0 for each ground atom of the
    /// affordance model `examples/affordance_model.pl` over the roles `main` (acted on) and
    /// `sec`: `shape(main|sec,cube|cylinder)`, `initRelDist(main,sec,1..4)` (clusters split at
    /// 6, 10, 14 cm), `initRelOri(main,sec,1..8)` (45° sectors of where sec lies, 1 = right),
    /// `touching(main,sec)`, `handMotion(main,sec,tap|push|grasp)`, `dispMag(main|sec,1..4)`
    /// (split at 1, 3, 5 cm), `dispOri(main|sec,1..8)` (all 0 when dispMag is 1) and
    /// `contact(main,sec)`. Learn the model from it with
    /// `tablog lfi examples/affordance_model.pl DATA.csv -O learned.pl`.
    #[command(verbatim_doc_comment)]
    Explore(ExploreArgs),
    /// The interactive toplevel: `?- Goal.` queries, clauses, `:help` for the commands.
    #[command(alias = "shell")]
    Repl(ReplArgs),
    /// The paper's experiment: `tablog experiment placement --seed 1`.
    Experiment(ExperimentArgs),
    /// A local web playground: editor, tasks, results, the tabletop and a REPL, in the browser.
    Web(WebArgs),
}

#[derive(clap::Args)]
pub struct WebArgs {
    /// Programs to offer first in the examples menu; programs read files only inside the
    /// first one's folder (or the current folder).
    pub files: Vec<PathBuf>,
    /// Port to listen on (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// Address to listen on; anything but 127.0.0.1 makes the playground reachable from
    /// other hosts.
    #[arg(long, default_value = "127.0.0.1")]
    pub host: String,
    /// Open the page in the default browser.
    #[arg(long)]
    pub open: bool,
    /// Time budget of each run in seconds (a run may ask for less).
    #[arg(long, default_value_t = 30.0, value_parser = seconds)]
    pub timeout: f64,
    /// Memory budget of each run in MiB.
    #[arg(long, value_name = "MIB", default_value_t = 2048)]
    pub max_memory: usize,
    /// The largest program accepted, in KiB.
    #[arg(long, value_name = "KIB", default_value_t = 1024)]
    pub max_program: usize,
    /// Runs at once (more are refused until one finishes).
    #[arg(long, default_value_t = 2)]
    pub max_runs: usize,
}

#[derive(clap::Args)]
pub struct ExperimentArgs {
    /// Which experiment (only `placement`: learn affordances, recognise concepts, plan).
    #[arg(value_enum)]
    pub name: ExperimentName,
    /// Seed of everything random (exploration, demonstrations, goals, noise).
    #[arg(long, default_value_t = 1, conflicts_with = "seeds")]
    pub seed: u64,
    /// Run every seed of a range `A-B` (or one seed `A`) over all cores and write a summary
    /// (per-seed rows, mean and standard deviation). Seeds 1-20 are for development, 101-120
    /// for the reported results.
    #[arg(long, value_parser = seed_range)]
    pub seeds: Option<(u64, u64)>,
    /// Planning model: `paper` (relational postconditions and rewards, the paper's method),
    /// `metric` (tablog's extension: metric postconditions, offset rewards), or both,
    /// comma-separated, on the same learned model.
    #[arg(long, value_enum, value_delimiter = ',', default_values_t = [SettingArg::Paper])]
    pub setting: Vec<SettingArg>,
    /// σ (cm) of the robot's perceived object centres, everywhere: exploration,
    /// demonstrations, recognition, the planner's state (the paper's vision: about 1 cm).
    #[arg(long, default_value_t = 1.0, value_parser = non_negative_cm)]
    pub perception_noise: f64,
    /// Scale of the arm's execution noise (1 = ±1 cm sideways, ±5° of direction, ±10 % speed).
    #[arg(long, default_value_t = tablog::experiment::DEFAULT_ACTION_NOISE, value_parser = action_noise_scale)]
    pub action_noise: f32,
    /// Directory for report.md and the learned programs.
    #[arg(short, long, default_value = "experiment-out")]
    pub out: PathBuf,
    /// Write one SVG strip per planned run into this directory (the paper's Fig. 5).
    #[arg(long)]
    pub render: Option<PathBuf>,
    /// Exploration trials for learning (a third as many more are held out for testing).
    #[arg(long, default_value_t = 1500, value_parser = at_least_one)]
    pub trials: usize,
    /// Demonstrations per concept.
    #[arg(long, default_value_t = 5, value_parser = at_least_one)]
    pub demos: usize,
    /// Goal configurations (the valid concept sequences are executed in turn until there are
    /// this many).
    #[arg(long, default_value_t = 20, value_parser = at_least_one)]
    pub goals: usize,
    /// Lookaheads of the planner, in concepts, each evaluated on every goal (1 is the paper's;
    /// 3 is allowed, and placed as many as 2 on seeds 1-3 at some 50 times the planning time).
    #[arg(long, value_delimiter = ',', default_values_t = [1, 2], value_parser = at_least_one)]
    pub lookahead: Vec<usize>,
    /// Write every planning program into this directory (`run_01_h2_step1_lookahead2.pl`: run,
    /// planner, step, and the lookahead it was written with).
    #[arg(long)]
    pub plans: Option<PathBuf>,
    /// Progress on stderr.
    #[arg(short, long)]
    pub verbose: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SettingArg {
    Paper,
    Metric,
}

impl SettingArg {
    pub fn setting(self) -> tablog::experiment::Setting {
        match self {
            SettingArg::Paper => tablog::experiment::Setting::Paper,
            SettingArg::Metric => tablog::experiment::Setting::Metric,
        }
    }
}

impl std::fmt::Display for SettingArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.setting().name())
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum ExperimentName {
    Placement,
}

#[derive(clap::Args)]
pub struct ReplArgs {
    /// Program files to load first.
    pub files: Vec<PathBuf>,
}

#[derive(clap::Args)]
pub struct CommonArgs {
    /// ProbLog model files, loaded in order into one program.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = StrategyFormat::Text)]
    pub format: StrategyFormat,
    /// Print the time spent in each stage (to stderr).
    #[arg(short, long)]
    pub verbose: bool,
    #[command(flatten)]
    pub budget: BudgetArgs,
}

/// What `ground` and `bn` share: the model, where the text goes, the budgets.
#[derive(clap::Args)]
pub struct ExportArgs {
    /// ProbLog model files, loaded in order into one program.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Write the text to this file instead of stdout (ProbLog's `-o`).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Print the time spent in each stage (to stderr).
    #[arg(short, long)]
    pub verbose: bool,
    #[command(flatten)]
    pub budget: BudgetArgs,
}

#[derive(clap::Args)]
pub struct GroundArgs {
    #[command(flatten)]
    pub export: ExportArgs,
    /// `pl`: a ProbLog program that runs again to the same answers; `dot`: the AND/OR graph
    /// for Graphviz; `cnf`: Clark's completion in DIMACS with MC-competition weights
    /// (`c p weight`), cycles unrolled into derivation levels; `text`: tablog's numbered
    /// listing.
    #[arg(long, value_enum, default_value_t = GroundFormat::Pl)]
    pub format: GroundFormat,
}

#[derive(clap::Args)]
pub struct BnArgs {
    #[command(flatten)]
    pub export: ExportArgs,
    /// `hugin` (`.net`), `xdsl` (GeNIe/SMILE), `uai08` (the UAI 2008 BAYES format) or `dot`
    /// (the graph).
    #[arg(long, value_enum, default_value_t = BnFormat::Hugin)]
    pub format: BnFormat,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum BnFormat {
    Hugin,
    Xdsl,
    Uai08,
    Dot,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum GroundFormat {
    Pl,
    Dot,
    Cnf,
    Text,
}

#[derive(clap::Args)]
pub struct DtArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// Search method: `exhaustive` is exact (branch and bound over the circuit, not enumeration),
    /// `local` a greedy single-flip local search (approximate).
    #[arg(short, long, value_enum, default_value_t = SearchArg::Exhaustive)]
    pub search: SearchArg,
    /// When the exact search runs out of time, stop with the error instead of printing the
    /// best strategy found and a bound on the optimum.
    #[arg(long)]
    pub strict: bool,
}

#[derive(clap::Args)]
pub struct MapArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// ProbLog 2.3's `problog map`: set each query to its more probable value separately and
    /// score the sum of those probabilities (instead of the joint MAP assignment).
    #[arg(long)]
    pub marginal: bool,
}

#[derive(clap::Args)]
pub struct MpeArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// Also print every probabilistic choice of the world (signed), after the queries.
    #[arg(long)]
    pub full: bool,
}

#[derive(clap::Args)]
pub struct SampleArgs {
    /// ProbLog model files, loaded in order into one program.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Number of samples (accepted by the evidence), at least 1.
    #[arg(short = 'N', short_alias = 'n', default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub samples: u64,
    /// Random seed: the same seed gives the same samples.
    #[arg(short, long, default_value_t = 0)]
    pub seed: u64,
    /// Print the estimated probability of each query instead of the samples, with its
    /// standard error and 95% interval.
    #[arg(long)]
    pub estimate: bool,
    /// How the evidence is taken into account: `rejection` draws worlds again until they
    /// satisfy it; `likelihood` fixes evidence on facts and weighs worlds by the likelihood
    /// of evidence on atoms with facts of their own (with --estimate); `mh` runs a
    /// Metropolis-Hastings chain over the worlds with the evidence, for rare evidence.
    #[arg(long, value_enum, default_value_t = SampleMethod::Rejection)]
    pub method: SampleMethod,
    /// Samples of the `mh` chain left out before the first one kept (burn-in).
    #[arg(long, default_value_t = 1000)]
    pub burn_in: usize,
    /// Output format of --estimate.
    #[arg(long, value_enum, default_value_t = StrategyFormat::Text)]
    pub format: StrategyFormat,
    /// Also print the sampled probabilistic choices.
    #[arg(long)]
    pub with_facts: bool,
    /// Print each sample's probability.
    #[arg(long)]
    pub with_probability: bool,
    /// Print each sample on one line.
    #[arg(long)]
    pub oneline: bool,
    /// Print samples as `evidence/1` facts (false queries too).
    #[arg(long)]
    pub as_evidence: bool,
    /// Print the time spent in each stage and the rejected samples (to stderr).
    #[arg(short, long)]
    pub verbose: bool,
    #[command(flatten)]
    pub budget: BudgetArgs,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SampleMethod {
    Rejection,
    Likelihood,
    Mh,
}

#[derive(clap::Args)]
pub struct LfiArgs {
    /// The model, with `t(_)::` / `t(P)::` / `t(_, X)::` parameters.
    pub model: PathBuf,
    /// Examples: ProbLog `.ev` files (interpretations separated by `---`) or `.csv` tables.
    #[arg(required = true)]
    pub examples: Vec<PathBuf>,
    /// Write the learned program (the model with the learned numbers) to this file.
    #[arg(short = 'O', long = "output-model")]
    pub output_model: Option<PathBuf>,
    /// Maximum number of EM iterations.
    #[arg(short = 'n', default_value_t = 10_000)]
    pub max_iter: usize,
    /// Stop when the convergence score improves by less than this.
    #[arg(short = 'd', default_value_t = 1e-10)]
    pub min_improv: f64,
    /// Seed of the random start values of `t(_)` (as `problog lfi -s`).
    #[arg(short = 's', long, default_value_t = 0)]
    pub seed: u64,
    /// Do not normalise the weights of tunable annotated disjunctions.
    #[arg(long)]
    pub nonormalize: bool,
    /// Normalise the weights of tunable annotated disjunctions (the default).
    #[arg(long, conflicts_with = "nonormalize")]
    pub normalize: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = StrategyFormat::Text)]
    pub format: StrategyFormat,
    /// Print the time spent in each stage and the example counts (to stderr).
    #[arg(short, long)]
    pub verbose: bool,
}

/// Budgets of one run: on exhaustion the run stops with a diagnostic naming the stage.
#[derive(clap::Args, Clone)]
pub struct BudgetArgs {
    /// Time budget in seconds for grounding and compilation together (ProbLog's `-t`).
    #[arg(short = 't', long, default_value_t = 300.0, value_parser = seconds, allow_negative_numbers = true)]
    pub timeout: f64,
    /// Node budget of the circuit (BDD nodes of one compilation).
    #[arg(long, default_value_t = 60_000_000)]
    pub max_nodes: usize,
    /// Memory budget in MiB: the process's resident memory while grounding, the circuits'
    /// size while compiling [default: 3/4 of the machine's memory].
    #[arg(long, value_name = "MIB")]
    pub max_memory: Option<usize>,
}

/// A count that must be at least 1 (trials, demonstrations, goals, lookahead).
/// A seed range `A-B` (A ≤ B) or one seed `A`.
pub fn seed_range(text: &str) -> Result<(u64, u64), String> {
    let number = |t: &str| {
        t.trim()
            .parse::<u64>()
            .map_err(|_| format!("`{t}` is not a seed (a whole number)"))
    };
    let (a, b) = match text.split_once('-') {
        Some((a, b)) => (number(a)?, number(b)?),
        None => {
            let a = number(text)?;
            (a, a)
        }
    };
    if a > b {
        return Err(format!(
            "the range {a}-{b} is empty (write the smaller seed first)"
        ));
    }
    if b - a >= 1000 {
        return Err(format!(
            "{} seeds is too many for one sweep (at most 1000)",
            b - a + 1
        ));
    }
    Ok((a, b))
}

/// A noise σ in cm: finite, 0 or more, at most 10.
pub fn non_negative_cm(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if (0.0..=10.0).contains(&v) => Ok(v),
        Ok(v) => Err(format!("{v} cm is outside 0..10 cm")),
        Err(_) => Err(format!("`{text}` is not a number of centimetres")),
    }
}

/// A scale of the arm's noise: finite, 0 to 5.
pub fn action_noise_scale(text: &str) -> Result<f32, String> {
    match text.trim().parse::<f32>() {
        Ok(v) if (0.0..=5.0).contains(&v) => Ok(v),
        Ok(v) => Err(format!("{v} is outside 0..5 (1 is the default arm)")),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

pub fn at_least_one(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1 (nothing can be learned, shown or planned from 0)".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("`{text}` is not a whole number")),
    }
}

/// A number of threads: a whole number, at least 1.
pub fn thread_count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if n > 0 => Ok(n),
        _ => Err(format!(
            "the number of threads must be a whole number from 1, not `{text}`"
        )),
    }
}

/// A time budget: a finite number of seconds, more than zero.
pub fn seconds(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 => Ok(s),
        Ok(_) => Err(format!(
            "the time budget must be a finite number of seconds above 0, not `{text}`"
        )),
        Err(_) => Err(format!("`{text}` is not a number of seconds")),
    }
}

impl BudgetArgs {
    /// Run options with these budgets; the time budget counts from `start`. With `verbose`,
    /// the compiler's progress goes to stderr about once a second.
    pub fn options(&self, start: std::time::Instant, verbose: bool) -> RunOptions {
        let max_memory = match self.max_memory {
            Some(mib) => mib.saturating_mul(1 << 20),
            None => tablog::default_memory_budget(),
        };
        let mut options = RunOptions::budgeted(start, self.timeout, max_memory);
        if verbose {
            options.compile.progress = Some(tablog_core::circuit::bdd::ProgressHook(
                std::sync::Arc::new(print_progress),
            ));
        } else if std::io::stderr().is_terminal() {
            // A long compilation is never silent: one line after a few seconds.
            let said = std::sync::atomic::AtomicBool::new(false);
            options.compile.progress = Some(tablog_core::circuit::bdd::ProgressHook(
                std::sync::Arc::new(move |p: &tablog_core::circuit::bdd::Progress| {
                    if !p.finished
                        && p.elapsed >= std::time::Duration::from_secs(3)
                        && !said.swap(true, std::sync::atomic::Ordering::Relaxed)
                    {
                        eprintln!(
                            "% still compiling: {} nodes, {}/{} components; -v shows progress, --timeout limits it, Ctrl-C stops",
                            p.nodes, p.components_done, p.components
                        );
                    }
                }),
            ));
        }
        options.compile.max_nodes = self.max_nodes;
        options
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum SearchArg {
    Exhaustive,
    Local,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum StrategyFormat {
    Text,
    Json,
}

#[derive(clap::Args)]
pub struct SimArgs {
    /// Scene file with `scene_object(Name, cube|cylinder, X, Y).` facts (cm).
    pub scene: PathBuf,
    /// An action to execute, in order: tap(O), push(O), grasp(O), insert(O, Shape).
    #[arg(long = "do", value_name = "ACTION")]
    pub actions: Vec<String>,
    /// Draw the steps: `OUT.svg`, a strip of frames (from above, with a side view, a 3-D
    /// view, a scale and a legend); `OUT.png`, the strip as an image; `OUT.html`, the same
    /// frames as an animation.
    #[arg(long, value_name = "OUT.svg|OUT.png|OUT.html")]
    pub render: Option<PathBuf>,
    /// Noise seed (overrides `scene_option(seed, S)`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Action noise scale, 1 = the default robot noise (overrides the scene's).
    #[arg(long)]
    pub action_noise: Option<f32>,
    /// Perception noise sigma in cm (overrides the scene's).
    #[arg(long)]
    pub perception_noise: Option<f64>,
    /// Print the time of each step (to stderr).
    #[arg(short, long)]
    pub verbose: bool,
}

#[derive(clap::Args)]
pub struct ExploreArgs {
    /// Number of two-object trials.
    #[arg(long, default_value_t = 100)]
    pub pairs: usize,
    /// Seed of the random scenes, actions and noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Output CSV file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Action noise scale (1 = the default robot noise).
    #[arg(long, default_value_t = 1.0)]
    pub action_noise: f32,
    /// Perception noise sigma in cm.
    #[arg(long, default_value_t = 0.0)]
    pub perception_noise: f64,
}

#[derive(clap::Args)]
pub struct ProbArgs {
    /// ProbLog model files, loaded in order into one program.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Print an intermediate representation instead of the results.
    #[arg(long, value_enum)]
    pub dump: Option<Stage>,
    /// Evaluate in log space: probabilities below f64's range print exactly (`8.7e-603`).
    #[arg(long)]
    pub logspace: bool,
    /// Write the results to this file instead of stdout (ProbLog's `-o`).
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Print a lower and an upper bound of every query (`q: [lo, hi]`): exact if the
    /// compilation finishes in half the time budget, else bounds that narrow in the rest of
    /// it (Ctrl-C prints them at once).
    #[arg(long, conflicts_with_all = ["strict", "dump", "logspace"])]
    pub bounds: bool,
    /// When exact inference runs out of its budget, stop with the error instead of printing
    /// the bounds reached.
    #[arg(long)]
    pub strict: bool,
    /// Bounds stop narrowing once every interval is at most this wide.
    #[arg(long, default_value_t = 1e-3, value_parser = gap)]
    pub gap: f64,
    /// Print the time spent in each stage (to stderr).
    #[arg(short, long)]
    pub verbose: bool,
    #[command(flatten)]
    pub budget: BudgetArgs,
}

/// An interval width: a number in [0, 1].
pub fn gap(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(g) if (0.0..=1.0).contains(&g) => Ok(g),
        _ => Err(format!(
            "the gap must be a number from 0 to 1, not `{text}`"
        )),
    }
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Format {
    Text,
    Json,
    Prolog,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum Stage {
    Ast,
    Ir,
    Ground,
    Circuit,
}

/// The `-v` progress of a compilation: one merged line per second for the portfolio's
/// members (each member reports from its own thread), naming the size of the component each
/// one is in, which is the slow one when a member's count stands still.
fn print_progress(p: &tablog_core::circuit::bdd::Progress) {
    use std::sync::Mutex;
    use std::time::{Duration, Instant};
    type Members = Vec<tablog_core::circuit::bdd::Progress>;
    static LATEST: Mutex<(Members, Option<Instant>)> = Mutex::new((Vec::new(), None));
    let mut latest = LATEST.lock().unwrap_or_else(|e| e.into_inner());
    let (members, printed) = &mut *latest;
    match members.iter_mut().find(|m| m.member == p.member) {
        Some(m) => *m = p.clone(),
        None => members.push(p.clone()),
    }
    let due = printed.is_none_or(|t| t.elapsed() >= Duration::from_secs(1));
    if !(due || p.finished) {
        return;
    }
    *printed = Some(Instant::now());
    let parts: Vec<String> = members
        .iter()
        .map(|m| {
            let state = if m.finished {
                "finished".to_string()
            } else {
                let atoms = m.component_atoms;
                let example = match (&m.component_atom, atoms) {
                    (Some(name), 1) => format!(": {name}"),
                    (Some(name), _) => format!(", {name} among them"),
                    (None, _) => String::new(),
                };
                format!(
                    "in a component of {atoms} atom{}{example}",
                    if atoms == 1 { "" } else { "s" }
                )
            };
            format!(
                "{} {}/{} components ({state}), {} nodes",
                m.member, m.components_done, m.components, m.nodes
            )
        })
        .collect();
    eprintln!(
        "% compile {:.2} s: {}",
        p.elapsed.as_secs_f64(),
        parts.join("; ")
    );
    if p.finished {
        // The next compilation (another query, the REPL's next input) starts afresh.
        members.clear();
        *printed = None;
    }
}
