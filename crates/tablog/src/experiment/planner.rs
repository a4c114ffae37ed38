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
use super::concept_model::{self, cm, spot, ConceptModel};
use super::concepts::{execute_concept, relation, Concept};
use super::{ExperimentError, Options};
use nalgebra::Vector2;
use std::fmt::{self, Write};
use std::path::Path;
use std::time::{Duration, Instant};
use tablog_core::diagnostics::ErrorClass;
use tablog_core::session::DtSearch;
use tablog_core::Term;
use tablog_sim::actions::Outcome;
use tablog_sim::rng::{derive, Rng};
use tablog_sim::{render, Object, Shape, State};

const ENUMERATE: u64 = 0xe1;
const GOAL: u64 = 0x90;
const RUN: u64 = 0x7a;

/// The initial scene's objects (cm); shapes are drawn per goal.
pub const INITIAL: [(&str, [f64; 2]); 2] = [("o1", [0.0, -4.0]), ("o2", [8.0, -1.0])];
/// Names of the objects brought in, in order.
pub const NEW: [&str; 2] = ["o3", "o4"];
/// Reward weights.
const EXACT: f64 = 10.0;
const ADJACENT: f64 = 3.0;
/// Reward for a pair whose offset is within [`PLACED_CM`] of the goal's.
const CLOSE: f64 = 10.0;
const UNDEFINED: f64 = -100.0;
/// Penalty for a goal pair of objects on the table that is not within [`PLACED_CM`] of its goal
/// offset where the lookahead ends: as much as the pair could earn ([`EXACT`] twice and
/// [`CLOSE`]). Pairs of objects not yet brought in count neither way, so a one-concept
/// lookahead moves a misplaced object before it inserts the last one (which ends the run):
/// without it, inserting paid at once and the object left to move stayed where it was.
const LOST: f64 = -(2.0 * EXACT + CLOSE);
/// Circuit size beyond which a planning step retries with a shorter lookahead.
const PLANNING_NODES: usize = 2_000_000;
/// Distance (cm) within which an object counts as placed.
pub const PLACED_CM: f64 = 5.0;

/// One executed or planned concept instance.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Step {
    pub concept: Concept,
    pub objects: [String; 2],
}

impl fmt::Display for Step {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}({},{})",
            self.concept.name(),
            self.objects[0],
            self.objects[1]
        )
    }
}

#[derive(Clone, Debug)]
pub struct Goal {
    pub sequence: Vec<Step>,
    pub initial: State,
    pub shapes: [Shape; 4],
    pub state: State,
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
    pub step_times: Vec<Duration>,
    pub outcomes: Vec<Outcome>,
}

impl Run {
    pub fn misplaced(&self) -> usize {
        self.errors
            .iter()
            .filter(|e| e.is_none_or(|d| d > PLACED_CM))
            .count()
    }
}

#[derive(Clone, Debug)]
pub struct Evaluation {
    pub valid_sequences: Vec<Vec<Step>>,
    pub goals: Vec<Goal>,
    pub runs: Vec<Run>,
}

fn initial_state(shapes: [Shape; 2]) -> State {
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

/// The next object to bring in, given the objects on the table.
fn next_new(state: &State) -> Option<&'static str> {
    NEW.iter().copied().find(|n| state.index_of(n).is_none())
}

/// Every concept instance applicable in form (right objects on the table).
fn candidates(state: &State) -> Vec<Step> {
    let names: Vec<String> = state.objects.iter().map(|o| o.name.clone()).collect();
    let mut out = Vec::new();
    for c in Concept::ALL {
        if c.inserts() {
            if let Some(n) = next_new(state) {
                out.extend(names.iter().map(|o2| Step {
                    concept: c,
                    objects: [n.to_string(), o2.clone()],
                }));
            }
        } else {
            for a in &names {
                out.extend(names.iter().filter(|b| *b != a).map(|b| Step {
                    concept: c,
                    objects: [a.clone(), b.clone()],
                }));
            }
        }
    }
    out
}

/// Whether a step's preconditions hold in a state (`new_shape`: the next object's shape).
fn applicable(models: &[ConceptModel], step: &Step, state: &State, new_shape: Shape) -> bool {
    let m = model_of(models, step.concept);
    let o2 = &state.objects[state
        .index_of(&step.objects[1])
        .expect("O2 is on the table")];
    if step.concept.inserts() {
        m.holds(spot(), cm(o2), [new_shape, o2.shape])
    } else {
        let o1 = &state.objects[state
            .index_of(&step.objects[0])
            .expect("O1 is on the table")];
        m.holds(cm(o1), cm(o2), [o1.shape, o2.shape])
    }
}

fn execute_step(
    models: &[ConceptModel],
    step: &Step,
    state: &State,
    shape: Shape,
    demonstrator: bool,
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
        rng,
    )
    .map_err(ExperimentError::sim("execution"))
}

/// Depth-first enumeration of the valid three-concept sequences.
fn enumerate(
    models: &[ConceptModel],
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
    for step in candidates(state) {
        let inserts_now = inserted + usize::from(step.concept.inserts());
        // Two insertions in all, the last concept inserting.
        if inserts_now > 2 || inserts_now + (left - 1) < 2 || (left == 1 && !step.concept.inserts())
        {
            continue;
        }
        if !applicable(models, &step, state, Shape::Cube) {
            continue;
        }
        let mut rng = Rng::new(derive(
            seed,
            ENUMERATE,
            out.len() as u64 * 31 + prefix.len() as u64,
        ));
        if let Some((next, _)) = execute_step(models, &step, state, Shape::Cube, true, &mut rng)? {
            prefix.push(step);
            enumerate(models, seed, &next, prefix, out)?;
            prefix.pop();
        }
    }
    Ok(())
}

fn shape_of(shapes: &[Shape; 4], name: &str) -> Shape {
    let i = INITIAL
        .iter()
        .map(|(n, _)| *n)
        .chain(NEW)
        .position(|n| n == name)
        .unwrap_or(0);
    shapes[i]
}

/// Executes a sequence from the initial scene; `None` when a precondition fails on the way.
fn make_goal(
    models: &[ConceptModel],
    sequence: &[Step],
    shapes: [Shape; 4],
    rng: &mut Rng,
) -> Result<Option<Goal>, ExperimentError> {
    let initial = initial_state([shapes[0], shapes[1]]);
    let mut state = initial.clone();
    for step in sequence {
        let shape = shape_of(&shapes, &step.objects[0]);
        if !applicable(models, step, &state, shape) {
            return Ok(None);
        }
        match execute_step(models, step, &state, shape, true, rng)? {
            Some((next, _)) => state = next,
            None => return Ok(None),
        }
    }
    Ok(Some(Goal {
        sequence: sequence.to_vec(),
        initial,
        shapes,
        state,
    }))
}

/// Concept instances that may apply at a later step of the lookahead (objects not yet
/// brought in included; the preconditions sort them out).
fn later_candidates(state: &State) -> Vec<Step> {
    let absent: Vec<&str> = NEW
        .iter()
        .copied()
        .filter(|n| state.index_of(n).is_none())
        .collect();
    let mut names: Vec<String> = state.objects.iter().map(|o| o.name.clone()).collect();
    names.extend(absent.iter().map(|n| n.to_string()));
    let mut out = Vec::new();
    for c in Concept::ALL {
        for a in &names {
            if c.inserts() != absent.contains(&a.as_str()) {
                continue;
            }
            out.extend(names.iter().filter(|b| *b != a).map(|b| Step {
                concept: c,
                objects: [a.clone(), b.clone()],
            }));
        }
    }
    out
}

/// The planning program: concept models, the perceived state (step 0), one decision AD per
/// step of the lookahead (`horizon` concepts), and the rewards on the state in which the run
/// ends (after the last step, or after the concept that brings in the last object).
pub fn planning_program(
    models: &[ConceptModel],
    interactions: &Interactions,
    state: &State,
    goal: &State,
    shapes: &[Shape; 4],
    horizon: usize,
) -> String {
    let mut p = concept_model::program(models, interactions);
    for c in 1..=horizon {
        let _ = writeln!(p, "step({c}).");
    }
    write_perceived(&mut p, state, shapes);
    write_decisions(&mut p, state, horizon);
    write_end_state(&mut p, horizon);
    // Every pair of the goal, and each object seen from the insertion spot (the robot's one
    // landmark: it tells a row on the left from a column in front).
    let mut pairs: Vec<(String, Vector2<f64>, String, Vector2<f64>)> = Vec::new();
    for (i, a) in goal.objects.iter().enumerate() {
        pairs.push(("spot".into(), spot(), a.name.clone(), cm(a)));
        for b in &goal.objects[i + 1..] {
            pairs.push((a.name.clone(), cm(a), b.name.clone(), cm(b)));
        }
    }
    for (x, pa, y, pb) in &pairs {
        write_pair_rewards(&mut p, x, *pa, y, *pb);
    }
    p
}

/// The perceived state (step 0): positions and shapes, and the objects still to bring in.
fn write_perceived(p: &mut String, state: &State, shapes: &[Shape; 4]) {
    p.push_str("\n% The perceived state (step 0) and the objects still to bring in.\n");
    for o in &state.objects {
        let c = cm(o);
        let _ = writeln!(
            p,
            "pos({}, {:.2}, {:.2}, 0). shape({}, {}).",
            o.name,
            c.x + 0.0,
            c.y + 0.0,
            o.name,
            o.shape.name()
        );
    }
    for (k, n) in NEW.iter().enumerate() {
        if state.index_of(n).is_none() {
            let _ = writeln!(p, "shape({n}, {}).", shape_of(shapes, n).name());
        }
        let _ = writeln!(p, "new_object({n}, {}).", k + 1);
    }
    let _ = writeln!(
        p,
        "new_objects({}). brought(0, {}).",
        NEW.len(),
        NEW.iter().filter(|n| state.index_of(n).is_some()).count()
    );
}

/// One decision AD per step: the applicable concept instances.
fn write_decisions(p: &mut String, state: &State, horizon: usize) {
    p.push_str("\n% One concept per step.\n");
    for c in 1..=horizon {
        let steps = if c == 1 {
            candidates(state)
        } else {
            later_candidates(state)
        };
        let decisions: Vec<String> = steps
            .iter()
            .map(|s| {
                format!(
                    "?::{}({},{},{c})",
                    s.concept.name(),
                    s.objects[0],
                    s.objects[1]
                )
            })
            .collect();
        let _ = writeln!(p, "{}.", decisions.join("; "));
    }
}

/// The state where the run ends, the relations read off it, and the penalty for executing a
/// concept where its preconditions fail.
fn write_end_state(p: &mut String, horizon: usize) {
    p.push_str("\n% Rewards: the goal's relations in the state where the run ends.\n");
    let _ = writeln!(
        p,
        "endstep(C) :- step(C), live(C), ended(C).\nendstep({horizon}) :- \\+ ended({horizon})."
    );
    p.push_str(
        "final(A, B, D, R) :- endstep(C), rel(A, B, D, R, C).\nundefined_live(C) :- undefined(C), live(C).\n\
         on_table(spot, C) :- endstep(C).\non_table(O, C) :- endstep(C), pos(O, _, _, 0).\n\
         on_table(O, C) :- endstep(C), new_object(O, K), brought(C, B), K =< B.\n",
    );
    let _ = writeln!(
        p,
        "% The finest relation: B's offset from A within {PLACED_CM} cm of the goal's offset (GX, GY).\n\
         offset(A, B, X, Y, C) :- pos(A, AX, AY, C), pos(B, BX, BY, C), A \\== B, X is BX - AX, Y is BY - AY.\n\
         offset(spot, B, X, Y, C) :- spot(SX, SY), pos(B, BX, BY, C), X is BX - SX, Y is BY - SY.\n\
         final_close(A, B, GX, GY) :- endstep(C), offset(A, B, X, Y, C),\n    \
         (X - GX) * (X - GX) + (Y - GY) * (Y - GY) < {}.",
        PLACED_CM * PLACED_CM
    );
    for c in 1..=horizon {
        let _ = writeln!(p, "utility(undefined_live({c}), {UNDEFINED}).");
    }
}

/// The rewards of one goal pair: B (`y`, at `pb` in the goal) seen from A (`x`, at `pa`).
fn write_pair_rewards(p: &mut String, x: &str, pa: Vector2<f64>, y: &str, pb: Vector2<f64>) {
    let (gd, gr) = relation(pa, pb);
    let adj_d: Vec<u8> = [gd.wrapping_sub(1), gd + 1]
        .into_iter()
        .filter(|d| (1..=4).contains(d))
        .collect();
    let adj_r = [(gr + 6) % 8 + 1, gr % 8 + 1];
    let _ = writeln!(p, "goal_dist({x},{y}) :- final({x}, {y}, {gd}, _).");
    let _ = writeln!(p, "goal_ori({x},{y}) :- final({x}, {y}, _, {gr}).");
    for d in adj_d {
        let _ = writeln!(p, "near_dist({x},{y}) :- final({x}, {y}, {d}, _).");
    }
    for r in adj_r {
        let _ = writeln!(p, "near_ori({x},{y}) :- final({x}, {y}, _, {r}).");
    }
    let _ = writeln!(
        p,
        "utility(goal_dist({x},{y}), {EXACT}). utility(goal_ori({x},{y}), {EXACT})."
    );
    let _ = writeln!(
        p,
        "utility(near_dist({x},{y}), {ADJACENT}). utility(near_ori({x},{y}), {ADJACENT})."
    );
    let g = pb - pa;
    let _ = writeln!(
        p,
        "goal_close({x},{y}) :- final_close({x}, {y}, {:.2}, {:.2}).\nutility(goal_close({x},{y}), {CLOSE}).\n\
         lost({x},{y}) :- endstep(C), on_table({x}, C), on_table({y}, C), \\+ goal_close({x},{y}).\nutility(lost({x},{y}), {LOST}).",
        g.x + 0.0,
        g.y + 0.0
    );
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

/// The first concept of the best plan for the current state, by `tablog dt`'s exact solver.
/// When the lookahead's circuit grows past [`PLANNING_NODES`] nodes, the step is planned
/// again one concept less far.
pub fn plan_step(
    models: &[ConceptModel],
    interactions: &Interactions,
    state: &State,
    goal: &Goal,
    horizon: usize,
    dump: Option<&Path>,
) -> Result<Option<Step>, ExperimentError> {
    let text = planning_program(
        models,
        interactions,
        state,
        &goal.state,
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
            return plan_step(models, interactions, state, goal, horizon - 1, dump);
        }
        Err(d) => return Err(ExperimentError::inference("planning", &session.sources, &d)),
    };
    // The first concept of the plan. A step may be left empty (its decisions irrelevant to
    // every reward: doing nothing is as good); then the next planned concept is the first.
    Ok(strategy
        .choices
        .iter()
        .filter(|c| c.value)
        .filter_map(|c| decision_step(&c.term))
        .min_by_key(|(c, _)| *c)
        .map(|(_, s)| s))
}

fn run_goal(
    models: &[ConceptModel],
    interactions: &Interactions,
    goal: &Goal,
    index: usize,
    horizon: usize,
    options: &Options,
) -> Result<Run, ExperimentError> {
    let mut rng = Rng::new(derive(options.seed, RUN, index as u64));
    let mut state = goal.initial.clone();
    let (mut plan, mut step_times, mut outcomes) = (Vec::new(), Vec::new(), Vec::new());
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
            plan_step(models, interactions, &state, goal, horizon, dump.as_deref())?
        };
        let Some(step) = next else {
            break;
        };
        step_times.push(started.elapsed());
        let shape = shape_of(&goal.shapes, &step.objects[0]);
        let brought_last = step.concept.inserts() && step.objects[0] == NEW[NEW.len() - 1];
        if let Some((next, mut outs)) = execute_step(models, &step, &state, shape, false, &mut rng)?
        {
            state = next;
            outcomes.append(&mut outs);
        }
        plan.push(step);
        if brought_last && state.index_of(NEW[NEW.len() - 1]).is_some() {
            break;
        }
    }
    let errors = goal
        .state
        .objects
        .iter()
        .map(|g| {
            state
                .index_of(&g.name)
                .map(|i| (cm(&state.objects[i]) - cm(g)).norm())
        })
        .collect();
    Ok(Run {
        goal: index,
        horizon,
        plan,
        final_state: state,
        errors,
        step_times,
        outcomes,
    })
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
    models: &[ConceptModel],
    interactions: &Interactions,
    options: &Options,
    horizons: &[usize],
) -> Result<Evaluation, ExperimentError> {
    let mut valid_sequences = Vec::new();
    enumerate(
        models,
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
            if let Some(g) = make_goal(models, &valid_sequences[s], shapes, &mut rng)? {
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
            .map(|&(horizon, i)| run_goal(models, interactions, &goals[i], i, horizon, options))
            .collect()
    };
    let mut runs = Vec::new();
    for (&(horizon, i), run) in jobs.iter().zip(done) {
        let run = run?;
        let g = &goals[i];
        if let Some(dir) = &options.render {
            let frames = render::frames(&g.initial, &run.outcomes);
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
