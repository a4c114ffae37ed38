//! Stage 4: concept models → goal configurations → planned runs, scored by the 5 cm test.
//!
//! - **Valid sequences**: from the initial two-object scene, every sequence of three concept
//!   instances whose preconditions hold when it is reached (checked on the simulated state)
//!   and that brings in two new objects, the last concept inserting the fourth.
//! - **Goals**: the valid sequences are executed in turn, with random shapes, by the
//!   demonstrator's own scripts until there are `goals` of them; its final relations (relDist, relOri of every pair)
//!   are the goal, its final positions the targets.
//! - **Runs**: from the same initial scene, the robot perceives the state, writes one
//!   DTProbLog program (the concept models, the perceived relations at step 0, one decision
//!   per applicable concept instance `?::nextTo(o3,o1,1); ...`, and the rewards), asks the
//!   exact solver for the best concept, executes its recognised basic actions, and re-plans,
//!   until the concept that brought in the fourth object (at most `max_plan` concepts).
//! - **Rewards**, on the state where the lookahead (or the run) ends: per goal pair (and each
//!   object seen from the insertion spot), 10 for its distance cluster and 10 for its
//!   orientation sector, 3 for an adjacent cluster or sector (orientation wraps around), 10
//!   when B's offset from A is within 5 cm of the goal's, −30 when both are on the table and
//!   it is not; −100 when a concept is executed where its preconditions fail (undefined).
//! - **Score**: an object is placed when it ends within 5 cm of its position in the goal.

use super::affordance::Interactions;
use super::concept_model::{cm, spot, ConceptModel};
use super::concepts::{execute_concept, perceive, Concept};
use super::program::{candidates, planning_program, shape_of};
pub use super::program::{Step, INITIAL, NEW, PLACED_CM};
use super::{ExperimentError, Noise, Options, Setting};
use nalgebra::Vector2;
use std::path::Path;
use std::time::{Duration, Instant};
use tablog_core::diagnostics::ErrorClass;
use tablog_core::session::DtSearch;
use tablog_core::Term;
use tablog_sim::actions::{self, Outcome};
use tablog_sim::perception::Percepts;
use tablog_sim::rng::{derive, Rng};
use tablog_sim::{render, Object, Shape, State};

const ENUMERATE: u64 = 0xe1;
const GOAL: u64 = 0x90;
const RUN: u64 = 0x7a;
/// Stream tags of the camera's readings of a goal configuration and during a run.
const GOAL_SENSE: u64 = 0x95;
const RUN_SENSE: u64 = 0x7b;

/// Circuit size beyond which a planning step retries with a shorter lookahead.
const PLANNING_NODES: usize = 2_000_000;

#[derive(Clone, Debug)]
pub struct Goal {
    pub sequence: Vec<Step>,
    pub initial: State,
    pub shapes: [Shape; 4],
    /// The goal configuration (its places are the targets of the 5 cm test).
    pub state: State,
    /// The robot's perception of it (what the planner is given as the goal).
    pub seen: Percepts,
}

/// The `horizon` of a run that replays the goal's own concept sequence with the recognised
/// actions instead of planning: what a planner that always found the generating plan would
/// reach under the execution noise.
pub const REPLAY_HORIZON: usize = 0;

#[derive(Clone, Debug)]
pub struct Run {
    pub goal: usize,
    /// Concepts of lookahead of the planner (1: the paper's; [`REPLAY_HORIZON`]: no planner).
    pub horizon: usize,
    pub plan: Vec<Step>,
    pub final_state: State,
    /// Per object o1..o4: distance to its target (cm), `None` when it never came in.
    pub errors: Vec<Option<f64>>,
    /// The same as the robot perceives the final scene and the goal.
    pub seen_errors: Vec<Option<f64>>,
    pub step_times: Vec<Duration>,
    pub outcomes: Vec<Outcome>,
    /// For each outcome, the index in `plan` of the concept it belongs to.
    pub outcome_steps: Vec<usize>,
}

impl Run {
    /// Objects not within [`PLACED_CM`] of their targets (true places).
    pub fn misplaced(&self) -> usize {
        misplaced(&self.errors)
    }

    /// Objects the robot sees more than [`PLACED_CM`] from where it saw them in the goal.
    pub fn misplaced_seen(&self) -> usize {
        misplaced(&self.seen_errors)
    }
}

fn misplaced(errors: &[Option<f64>]) -> usize {
    errors
        .iter()
        .filter(|e| e.is_none_or(|d| d > PLACED_CM))
        .count()
}

#[derive(Clone, Debug)]
pub struct Evaluation {
    pub valid_sequences: Vec<Vec<Step>>,
    pub goals: Vec<Goal>,
    pub runs: Vec<Run>,
}

/// The initial scene with the given shapes of o1 and o2.
pub fn initial_state(shapes: [Shape; 2]) -> State {
    let objects = INITIAL
        .iter()
        .zip(shapes)
        .map(|((n, [x, y]), s)| {
            Object::resting(n, s, (*x / 100.0) as f32, (*y / 100.0) as f32, 0.0)
        })
        .collect();
    State { objects }
}

fn model_of(models: &[ConceptModel], c: Concept) -> &ConceptModel {
    models
        .iter()
        .find(|m| m.concept == c)
        .expect("a model for every concept")
}

/// Whether a step's preconditions hold for objects found by `at` (centre in cm and shape;
/// `None` when absent, which fails them); `new_shape` is the shape of an object it inserts.
fn preconditions_hold(
    models: &[ConceptModel],
    step: &Step,
    at: impl Fn(&str) -> Option<(Vector2<f64>, Shape)>,
    new_shape: Shape,
    seen: bool,
) -> bool {
    let m = model_of(models, step.concept);
    let Some((p2, s2)) = at(&step.objects[1]) else {
        return false;
    };
    if step.concept.inserts() {
        m.holds(spot(), p2, [new_shape, s2], seen)
    } else {
        at(&step.objects[0]).is_some_and(|(p1, s1)| m.holds(p1, p2, [s1, s2], seen))
    }
}

/// Whether a step's preconditions hold in a simulated state (`new_shape`: the next object's
/// shape).
fn applicable(models: &[ConceptModel], step: &Step, state: &State, new_shape: Shape) -> bool {
    let at = |name: &str| {
        state
            .index_of(name)
            .map(|i| (cm(&state.objects[i]), state.objects[i].shape))
    };
    preconditions_hold(models, step, at, new_shape, false)
}

fn execute_step(
    models: &[ConceptModel],
    step: &Step,
    state: &State,
    shape: Shape,
    demonstrator: bool,
    arm: &actions::Noise,
    rng: &mut Rng,
) -> Result<Option<(State, Vec<Outcome>)>, ExperimentError> {
    let script = if demonstrator {
        step.concept.script().to_vec()
    } else {
        model_of(models, step.concept).actions()
    };
    execute_concept(
        step.concept,
        [&step.objects[0], &step.objects[1]],
        shape,
        &script,
        state,
        arm,
        rng,
    )
    .map_err(ExperimentError::sim("execution"))
}

/// Everything a planning step uses: the learned models, the setting, and the robot's noise.
#[derive(Clone, Copy, Debug)]
pub struct Planner<'a> {
    pub models: &'a [ConceptModel],
    pub interactions: &'a Interactions,
    pub setting: Setting,
    pub noise: Noise,
}

fn names(state: &State) -> Vec<String> {
    state.objects.iter().map(|o| o.name.clone()).collect()
}

/// Depth-first enumeration of the valid three-concept sequences.
fn enumerate(
    planner: &Planner,
    seed: u64,
    state: &State,
    prefix: &mut Vec<Step>,
    out: &mut Vec<Vec<Step>>,
) -> Result<(), ExperimentError> {
    let inserted = prefix.iter().filter(|s| s.concept.inserts()).count();
    if prefix.len() == 3 {
        if inserted == 2 && prefix.last().is_some_and(|s| s.concept.inserts()) {
            out.push(prefix.clone());
        }
        return Ok(());
    }
    let left = 3 - prefix.len();
    for step in candidates(&names(state)) {
        let inserts_now = inserted + usize::from(step.concept.inserts());
        // Two insertions in all, the last concept inserting.
        if inserts_now > 2 || inserts_now + (left - 1) < 2 || (left == 1 && !step.concept.inserts())
        {
            continue;
        }
        if !applicable(planner.models, &step, state, Shape::Cube) {
            continue;
        }
        let mut rng = Rng::new(derive(
            seed,
            ENUMERATE,
            out.len() as u64 * 31 + prefix.len() as u64,
        ));
        let arm = planner.noise.arm();
        if let Some((next, _)) = execute_step(
            planner.models,
            &step,
            state,
            Shape::Cube,
            true,
            &arm,
            &mut rng,
        )? {
            prefix.push(step);
            enumerate(planner, seed, &next, prefix, out)?;
            prefix.pop();
        }
    }
    Ok(())
}

/// Executes a sequence from the initial scene; `None` when a precondition fails on the way.
/// The goal is perceived through the camera reading `reading`.
fn make_goal(
    planner: &Planner,
    sequence: &[Step],
    shapes: [Shape; 4],
    reading: u64,
    rng: &mut Rng,
) -> Result<Option<Goal>, ExperimentError> {
    let initial = initial_state([shapes[0], shapes[1]]);
    let mut state = initial.clone();
    let arm = planner.noise.arm();
    for step in sequence {
        let shape = shape_of(&shapes, &step.objects[0]);
        if !applicable(planner.models, step, &state, shape) {
            return Ok(None);
        }
        match execute_step(planner.models, step, &state, shape, true, &arm, rng)? {
            Some((next, _)) => state = next,
            None => return Ok(None),
        }
    }
    Ok(Some(Goal {
        sequence: sequence.to_vec(),
        initial,
        shapes,
        seen: perceive(&state, &planner.noise, reading),
        state,
    }))
}

/// A decision atom `nextTo(o3,o1,1)` as (step number, step).
fn decision_step(decision: &Term) -> Option<(usize, Step)> {
    let (f, _) = decision.functor()?;
    let concept = Concept::ALL.into_iter().find(|c| c.name() == f)?;
    match decision.args() {
        [a, b, c] => Some((
            usize::try_from(c.as_int()?).ok()?,
            Step {
                concept,
                objects: [a.to_string(), b.to_string()],
            },
        )),
        _ => None,
    }
}

/// The first concept of the best plan for the perceived state `seen`, by `tablog dt`'s exact
/// solver. When the lookahead's circuit grows past [`PLANNING_NODES`] nodes, the step is
/// planned again one concept less far.
pub fn plan_step(
    planner: &Planner,
    seen: &Percepts,
    goal: &Goal,
    horizon: usize,
    dump: Option<&Path>,
) -> Result<Option<Step>, ExperimentError> {
    let text = planning_program(
        planner.models,
        planner.interactions,
        planner.setting,
        seen,
        &goal.seen,
        &goal.shapes,
        horizon,
    );
    if let Some(prefix) = dump {
        let mut path = prefix.as_os_str().to_owned();
        path.push(format!("_lookahead{horizon}.pl"));
        write_file(Path::new(&path), &text)?;
    }
    let mut session = crate::session();
    session
        .load_source("planning.pl", &text, Path::new("."))
        .map_err(|d| ExperimentError::inference("planning", &session.sources, &d))?;
    let mut options = super::reproducible();
    options.compile.max_nodes = PLANNING_NODES;
    let strategy = match session.decide(&options, DtSearch::Exact) {
        Ok((strategy, _)) => strategy,
        // A lookahead too wide to compile: plan one concept less far.
        Err(d)
            if horizon > 1
                && d.iter().any(|x| {
                    matches!(
                        x.class,
                        ErrorClass::CompilationLimit | ErrorClass::GroundingLimit
                    )
                }) =>
        {
            return plan_step(planner, seen, goal, horizon - 1, dump);
        }
        Err(d) => return Err(ExperimentError::inference("planning", &session.sources, &d)),
    };
    // The first concept of the plan. A step may be left empty (its decisions irrelevant to
    // every reward: doing nothing is as good); then the next planned concept is the first.
    let first = strategy
        .choices
        .iter()
        .filter(|c| c.value)
        .filter_map(|c| decision_step(&c.term))
        .min_by_key(|(c, _)| *c)
        .map(|(_, s)| s);
    // When no concept's preconditions hold where the robot stands, every choice is the
    // undefined state and the solver's pick is arbitrary: the robot stops instead of acting
    // blindly (seed 2, a development seed: such picks pushed an object 0.5 to 1.5 m away).
    Ok(first.filter(|s| applicable_seen(planner.models, s, seen, &goal.shapes)))
}

/// Whether a step's preconditions hold in the perceived state.
fn applicable_seen(
    models: &[ConceptModel],
    step: &Step,
    seen: &Percepts,
    shapes: &[Shape; 4],
) -> bool {
    let at = |name: &str| {
        seen.objects
            .iter()
            .find(|o| o.name == name)
            .map(|o| (o.xy, o.shape))
    };
    preconditions_hold(models, step, at, shape_of(shapes, &step.objects[0]), true)
}

/// The distance of every goal object from its target in `end`, `None` when it is absent.
fn distances(goal: &[(String, Vector2<f64>)], end: &[(String, Vector2<f64>)]) -> Vec<Option<f64>> {
    goal.iter()
        .map(|(name, target)| {
            end.iter()
                .find(|(n, _)| n == name)
                .map(|(_, at)| (at - target).norm())
        })
        .collect()
}

fn run_goal(
    planner: &Planner,
    goal: &Goal,
    index: usize,
    horizon: usize,
    options: &Options,
) -> Result<Run, ExperimentError> {
    let mut rng = Rng::new(derive(options.seed, RUN, index as u64));
    let reading = |step: usize| {
        derive(
            options.seed,
            RUN_SENSE,
            (index as u64) * 10_000 + (horizon as u64) * 100 + step as u64,
        )
    };
    let arm = planner.noise.arm();
    let mut state = goal.initial.clone();
    let (mut plan, mut step_times, mut outcomes) = (Vec::new(), Vec::new(), Vec::new());
    let mut outcome_steps = Vec::new();
    while plan.len() < options.max_plan {
        let started = Instant::now();
        let dump = options.plans.as_ref().map(|dir| {
            dir.join(format!(
                "run_{:02}_h{horizon}_step{}",
                index + 1,
                plan.len() + 1
            ))
        });
        let next = if horizon == REPLAY_HORIZON {
            goal.sequence.get(plan.len()).cloned()
        } else {
            // The planner's state is what the camera sees, never the simulator's poses.
            let seen = perceive(&state, &planner.noise, reading(plan.len()));
            plan_step(planner, &seen, goal, horizon, dump.as_deref())?
        };
        let Some(step) = next else {
            break;
        };
        step_times.push(started.elapsed());
        let shape = shape_of(&goal.shapes, &step.objects[0]);
        let brought_last = step.concept.inserts() && step.objects[0] == NEW[NEW.len() - 1];
        if let Some((next, mut outs)) =
            execute_step(planner.models, &step, &state, shape, false, &arm, &mut rng)?
        {
            state = next;
            outcome_steps.extend(std::iter::repeat_n(plan.len(), outs.len()));
            outcomes.append(&mut outs);
        }
        plan.push(step);
        if brought_last && state.index_of(NEW[NEW.len() - 1]).is_some() {
            break;
        }
    }
    let places = |s: &State| -> Vec<(String, Vector2<f64>)> {
        s.objects.iter().map(|o| (o.name.clone(), cm(o))).collect()
    };
    let seen_places = |p: &Percepts| -> Vec<(String, Vector2<f64>)> {
        p.objects.iter().map(|o| (o.name.clone(), o.xy)).collect()
    };
    let errors = distances(&places(&goal.state), &places(&state));
    let final_seen = perceive(&state, &planner.noise, reading(options.max_plan + 1));
    let seen_errors = distances(&seen_places(&goal.seen), &seen_places(&final_seen));
    Ok(Run {
        goal: index,
        horizon,
        plan,
        final_state: state,
        errors,
        seen_errors,
        step_times,
        outcomes,
        outcome_steps,
    })
}

/// The strip of one run (the paper's Fig. 5): each frame under a band naming its concept, the
/// goal's places as ghosts, the misplaced objects marked in the last frame.
pub fn strip(goal: &Goal, run: &Run) -> Vec<render::Frame> {
    let mut frames = render::frames(&goal.initial, &run.outcomes);
    let last = frames.len() - 1;
    for (k, f) in frames.iter_mut().enumerate() {
        f.ghosts = goal.state.objects.clone();
        match k.checked_sub(1).and_then(|i| run.outcome_steps.get(i)) {
            Some(&step) => {
                f.band = Some(format!("concept {}: {}", step + 1, run.plan[step]));
                f.band_index = step + 1;
            }
            None => f.band = Some("start (dotted: the goal)".into()),
        }
    }
    frames[last].marked = goal
        .state
        .objects
        .iter()
        .zip(&run.errors)
        .filter(|(_, e)| e.is_some_and(|d| d > PLACED_CM))
        .map(|(o, _)| o.name.clone())
        .collect();
    frames
}

/// Writes a file, making its directory first.
fn write_file(path: &Path, text: &str) -> Result<(), ExperimentError> {
    path.parent()
        .map_or(Ok(()), std::fs::create_dir_all)
        .and_then(|_| std::fs::write(path, text))
        .map_err(|e| ExperimentError::Io(format!("cannot write {}: {e}", path.display())))
}

/// Valid sequences, goals and one planned run per goal.
pub fn evaluate(
    planner: &Planner,
    options: &Options,
    horizons: &[usize],
) -> Result<Evaluation, ExperimentError> {
    let mut valid_sequences = Vec::new();
    enumerate(
        planner,
        options.seed,
        &initial_state([Shape::Cube, Shape::Cube]),
        &mut Vec::new(),
        &mut valid_sequences,
    )?;
    let mut goals = Vec::new();
    // Round robin over the sequences; a sequence whose preconditions fail ten times in a row
    // (noise) is given up.
    let mut given_up = vec![false; valid_sequences.len()];
    let mut k = 0;
    while goals.len() < options.goals && given_up.iter().any(|g| !g) {
        let s = k % valid_sequences.len();
        k += 1;
        if given_up[s] {
            continue;
        }
        let mut rng = Rng::new(derive(options.seed, GOAL, k as u64));
        let mut made = false;
        for _attempt in 0..10 {
            let shapes = [0; 4].map(|_| Shape::ALL[rng.below(2)]);
            let reading = derive(options.seed, GOAL_SENSE, k as u64);
            if let Some(g) = make_goal(planner, &valid_sequences[s], shapes, reading, &mut rng)? {
                goals.push(g);
                made = true;
                break;
            }
        }
        given_up[s] = !made;
    }
    // Every (planner, goal) run is independent (its own random stream, its own sessions):
    // they go over all cores, and are collected in order, so the runs are the serial ones.
    let jobs: Vec<(usize, usize)> = std::iter::once(&REPLAY_HORIZON)
        .chain(horizons)
        .flat_map(|&horizon| (0..goals.len()).map(move |i| (horizon, i)))
        .collect();
    let done: Vec<Result<Run, ExperimentError>> = {
        use rayon::prelude::*;
        jobs.par_iter()
            .map(|&(horizon, i)| run_goal(planner, &goals[i], i, horizon, options))
            .collect()
    };
    let mut runs = Vec::new();
    for (&(horizon, i), run) in jobs.iter().zip(done) {
        let run = run?;
        let g = &goals[i];
        if let Some(dir) = &options.render {
            let frames = strip(g, &run);
            let path = dir.join(format!("run_{:02}_h{horizon}.svg", i + 1));
            write_file(&path, &render::svg(&frames))?;
        }
        if options.verbose {
            let plan: Vec<String> = run.plan.iter().map(ToString::to_string).collect();
            eprintln!(
                "[experiment] horizon {horizon}, run {}: {} misplaced, plan {}",
                i + 1,
                run.misplaced(),
                plan.join(" ")
            );
        }
        runs.push(run);
    }
    Ok(Evaluation {
        valid_sequences,
        goals,
        runs,
    })
}
