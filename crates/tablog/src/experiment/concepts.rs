//! Stage 2: the five high-level concepts, their demonstrations, and recognition of the basic
//! actions behind them: seed → [`Demonstrations`] → (with the learned model) [`Recognition`].
//!
//! A concept `c(O1, O2)` relates a main object O1 to a reference object O2 (`docs/experiment.md`
//! has the pictures): `nextTo`, `moveAround` and `inaRow` first insert O1 at the default spot
//! ([`tablog_sim::actions::INSERT_AT`]) and then move it; `makeSpace` and `moveAway` move objects
//! already on the table. Each demonstration is a fresh two-object scene with the concept's
//! layout, jittered by up to 1 cm, with shapes varied over the demonstrations and the robot's
//! action noise on. The recogniser is given only the percepts before and the effects after
//! every step: which object acted is read off the displacements (the object that moved most
//! over the demonstrations), and the action is argmax_A Σ_i ln P(A | O_t^i, E_t^i).

use super::affordance::{self, Model, ACTIONS};
use super::ExperimentError;
use super::Noise;
use nalgebra::Vector2;
use tablog_sim::actions::{self, execute, Action, Outcome, INSERT_AT};
use tablog_sim::perception::{effects, percepts, rel_dist_cluster, sector_of, Effects, Percepts};
use tablog_sim::rng::{derive, Rng};
use tablog_sim::{world, Object, Shape, SimError, State};

/// Stream tag of the demonstrations' randomness.
const DEMO: u64 = 0xde;
/// Stream tag of the camera's readings during the demonstrations.
const DEMO_SENSE: u64 = 0xd5;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Concept {
    NextTo,
    MoveAround,
    InaRow,
    MakeSpace,
    MoveAway,
}

/// Which of the concept's two objects a step acts on: 0 = O1, 1 = O2.
pub type Role = usize;

impl Concept {
    pub const ALL: [Concept; 5] = [
        Concept::NextTo,
        Concept::MoveAround,
        Concept::InaRow,
        Concept::MakeSpace,
        Concept::MoveAway,
    ];

    /// The name used in programs (`nextTo(O1, O2, C)`).
    pub fn name(self) -> &'static str {
        match self {
            Concept::NextTo => "nextTo",
            Concept::MoveAround => "moveAround",
            Concept::InaRow => "inaRow",
            Concept::MakeSpace => "makeSpace",
            Concept::MoveAway => "moveAway",
        }
    }

    /// Whether the concept starts by putting O1 (a new object) on the table.
    pub fn inserts(self) -> bool {
        matches!(
            self,
            Concept::NextTo | Concept::MoveAround | Concept::InaRow
        )
    }

    /// The demonstrator's basic actions, in order (hidden from the recogniser).
    pub fn script(self) -> &'static [(&'static str, Role)] {
        match self {
            Concept::NextTo => &[("push", 0)],
            Concept::MoveAround => &[("tap", 0), ("push", 0), ("push", 0)],
            Concept::InaRow => &[("tap", 0), ("push", 0)],
            Concept::MakeSpace => &[("tap", 0), ("grasp", 1)],
            Concept::MoveAway => &[("push", 0), ("grasp", 0)],
        }
    }

    /// Where O2 stands relative to O1 when demonstration `demo` starts (cm; O1 is at the
    /// insertion spot for the inserting concepts). nextTo is shown against an object 11 cm
    /// and 9 cm ahead in turn (distance clusters 3 and 2), so its preconditions keep only the
    /// direction: with one distance, it could not be used where an earlier concept had pushed
    /// the reference object a little less far than in the goal's making (seed 1: 13 → 18 of
    /// 20 runs placed everything).
    fn layout(self, demo: usize) -> [f64; 2] {
        match self {
            Concept::NextTo if demo % 2 == 1 => [0.0, 9.0],
            Concept::NextTo => [0.0, 11.0],
            Concept::MoveAround | Concept::InaRow => [0.0, 8.0],
            Concept::MakeSpace => [12.0, 0.0],
            Concept::MoveAway => [-8.0, 0.0],
        }
    }

    /// One line for the report.
    pub fn description(self) -> &'static str {
        match self {
            Concept::NextTo => "insert O1 in front of O2, push it up against O2",
            Concept::MoveAround => "insert O1 in front of O2, tap it left, push it twice past O2",
            Concept::InaRow => {
                "insert O1 in front of O2, tap it left, push it level with O2 (a row)"
            }
            Concept::MakeSpace => "tap O1 left, carry O2 to the right and away: room between them",
            Concept::MoveAway => "push O1 away, then carry it further right and away from O2",
        }
    }
}

/// Names of the concept's objects in a demonstration.
pub const DEMO_NAMES: [&str; 2] = ["a", "b"];

/// One step of a demonstration as the recogniser sees it (plus the hidden truth).
#[derive(Clone, Debug)]
pub struct StepRecord {
    pub truth: &'static str,
    pub true_actor: Role,
    pub before: Percepts,
    pub effects: Effects,
    /// Index of O1 and O2 in `before` (and in `effects`).
    pub index: [usize; 2],
}

/// One demonstration: the scene before the concept, the concept's start (after the insertion,
/// for an inserting concept), each step, and what the robot perceived at the start and the end
/// (`seen_start`, `seen_end`, the steps' percepts): it learns from those, never from the
/// simulator's poses.
#[derive(Clone, Debug)]
pub struct Demo {
    pub initial: State,
    pub start: State,
    pub seen_start: Percepts,
    pub seen_end: Percepts,
    pub steps: Vec<StepRecord>,
    pub outcomes: Vec<Outcome>,
}

#[derive(Clone, Debug)]
pub struct Demonstrations {
    pub concept: Concept,
    pub demos: Vec<Demo>,
}

/// The relation (relDist, relOri) of `b` seen from `a`, from exact positions in cm.
pub fn relation(a: Vector2<f64>, b: Vector2<f64>) -> (u8, u8) {
    (rel_dist_cluster((b - a).norm()), sector_of(b - a))
}

/// The camera's reading `seed` of a state: centres with the perception noise, touching from
/// the physics (contact is seen from the overlap of segmented areas, which a centimetre of
/// noise does not change).
pub fn perceive(state: &State, noise: &Noise, seed: u64) -> Percepts {
    percepts(state, world::touching(state), &noise.sensor(seed))
}

/// Runs one action under the arm's noise; a failed precondition (a grasp that cannot be done)
/// is `Ok(None)`.
pub fn try_action(
    state: &State,
    action: &Action,
    arm: &actions::Noise,
    rng: &mut Rng,
) -> Result<Option<Outcome>, SimError> {
    match execute(state, action, arm, rng) {
        Ok(o) => Ok(Some(o)),
        Err(SimError::ActionFailed { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

fn action(verb: &str, object: &str) -> Action {
    match verb {
        "tap" => Action::Tap(object.to_string()),
        "push" => Action::Push(object.to_string()),
        _ => Action::Grasp(object.to_string()),
    }
}

/// Executes a concept instance on `state` with a given script: the insertion of `o1` (with
/// `shape`) when the concept inserts, then each (verb, role). A step whose preconditions fail
/// in the simulator is skipped; an insertion onto an occupied spot fails the whole concept
/// (`Ok(None)`).
pub fn execute_concept(
    concept: Concept,
    objects: [&str; 2],
    shape: Shape,
    script: &[(&'static str, Role)],
    state: &State,
    arm: &actions::Noise,
    rng: &mut Rng,
) -> Result<Option<(State, Vec<Outcome>)>, SimError> {
    let mut outcomes = Vec::new();
    let mut now = state.clone();
    if concept.inserts() {
        match try_action(
            &now,
            &Action::Insert(objects[0].to_string(), shape),
            arm,
            rng,
        )? {
            Some(o) => {
                now = o.after.clone();
                outcomes.push(o);
            }
            None => return Ok(None),
        }
    }
    for (verb, role) in script {
        if let Some(o) = try_action(&now, &action(verb, objects[*role]), arm, rng)? {
            now = o.after.clone();
            outcomes.push(o);
        }
    }
    Ok(Some((now, outcomes)))
}

/// How far (cm, in x and in y) a demonstration's objects stray from the concept's layout,
/// within the layout's relation. (A 2 cm jitter everywhere made several concepts' distance
/// preconditions vanish at once; the planner then inserted in front of objects whose push it
/// could not predict, and seed 1 fell to 10 of 20 runs. nextTo's two distances, above, are
/// the targeted form of it.)
pub const JITTER_CM: f64 = 1.0;

fn demo_shapes(i: usize) -> [Shape; 2] {
    [Shape::ALL[i % 2], Shape::ALL[(i / 2) % 2]]
}

/// One demonstration of `concept`, drawn from its own random stream, seen through the
/// robot's camera (reading `k` of the demonstration is the state after its `k`-th action).
fn demonstrate(
    concept: Concept,
    seed: u64,
    i: usize,
    noise: &Noise,
) -> Result<Demo, ExperimentError> {
    let stream = (concept as u64) * 1000 + i as u64;
    let mut rng = Rng::new(derive(seed, DEMO, stream));
    let reading = |k: usize| derive(seed, DEMO_SENSE, stream * 100 + k as u64);
    let arm = noise.arm();
    let shapes = demo_shapes(i);
    let [dx, dy] = concept.layout(i);
    let home = if concept.inserts() {
        Vector2::new(
            f64::from(INSERT_AT[0]) * 100.0,
            f64::from(INSERT_AT[1]) * 100.0,
        )
    } else {
        Vector2::new(0.0, 0.0)
    };
    let nominal = relation(home, home + Vector2::new(dx, dy));
    let [na, nb] = DEMO_NAMES;
    for _attempt in 0..100 {
        let jitter = |r: &mut Rng| {
            Vector2::new(
                r.uniform(-JITTER_CM, JITTER_CM),
                r.uniform(-JITTER_CM, JITTER_CM),
            )
        };
        let a = if concept.inserts() {
            home
        } else {
            home + jitter(&mut rng)
        };
        let b = home + Vector2::new(dx, dy) + jitter(&mut rng);
        if relation(a, b) != nominal {
            continue;
        }
        let yaw = |r: &mut Rng| r.uniform(-5.0, 5.0).to_radians() as f32;
        let place = |name: &str, s: Shape, p: Vector2<f64>, r: &mut Rng| {
            Object::resting(name, s, (p.x / 100.0) as f32, (p.y / 100.0) as f32, yaw(r))
        };
        let mut initial = State {
            objects: vec![place(nb, shapes[1], b, &mut rng)],
        };
        if !concept.inserts() {
            initial.objects.insert(0, place(na, shapes[0], a, &mut rng));
        }
        let mut now = initial.clone();
        let mut outcomes = Vec::new();
        if concept.inserts() {
            let Some(o) = try_action(&now, &Action::Insert(na.into(), shapes[0]), &arm, &mut rng)
                .map_err(ExperimentError::sim("demonstration"))?
            else {
                continue;
            };
            now = o.after.clone();
            outcomes.push(o);
        }
        let start = now.clone();
        let mut steps = Vec::new();
        let mut failed = false;
        for (k, (verb, role)) in concept.script().iter().enumerate() {
            let before = perceive(&now, noise, reading(k));
            let index = [
                now.index_of(na).expect("O1 is on the table"),
                now.index_of(nb).expect("O2 is on the table"),
            ];
            match try_action(&now, &action(verb, DEMO_NAMES[*role]), &arm, &mut rng)
                .map_err(ExperimentError::sim("demonstration"))?
            {
                Some(o) => {
                    let eff = effects(&o, &noise.sensor(reading(k)), &noise.sensor(reading(k + 1)));
                    steps.push(StepRecord {
                        truth: verb,
                        true_actor: *role,
                        before,
                        effects: eff,
                        index,
                    });
                    now = o.after.clone();
                    outcomes.push(o);
                }
                None => {
                    failed = true;
                    break;
                }
            }
        }
        if failed {
            continue;
        }
        let steps_done = steps.len();
        return Ok(Demo {
            initial,
            seen_start: perceive(&start, noise, reading(0)),
            seen_end: perceive(&now, noise, reading(steps_done)),
            start,
            steps,
            outcomes,
        });
    }
    Err(ExperimentError::Io(format!(
        "no executable demonstration of {} in 100 draws",
        concept.name()
    )))
}

/// `n` demonstrations of every concept.
pub fn demonstrate_all(
    seed: u64,
    n: usize,
    noise: &Noise,
) -> Result<Vec<Demonstrations>, ExperimentError> {
    Concept::ALL
        .iter()
        .map(|&concept| {
            Ok(Demonstrations {
                concept,
                demos: (0..n)
                    .map(|i| demonstrate(concept, seed, i, noise))
                    .collect::<Result<_, _>>()?,
            })
        })
        .collect()
}

/// The recognition of one step.
#[derive(Clone, Debug)]
pub struct StepRecognition {
    pub truth: &'static str,
    pub true_actor: Role,
    /// The object found to act (the one that moved most over the demonstrations).
    pub actor: Role,
    pub recognised: Option<&'static str>,
    /// Σ_i ln((1 − ε) P(A | O_t^i, E_t^i) + ε/3) per action of [`ACTIONS`] ([`recognise`]).
    pub log_scores: [f64; 3],
}

#[derive(Clone, Debug)]
pub struct Recognition {
    pub concept: Concept,
    pub steps: Vec<StepRecognition>,
}

impl Recognition {
    /// Steps whose action and acting object were both recognised.
    pub fn correct(&self) -> usize {
        self.steps
            .iter()
            .filter(|s| s.recognised == Some(s.truth) && s.actor == s.true_actor)
            .count()
    }

    /// The script the robot executes for this concept: the recognised actions. A step that
    /// could not be recognised is left out.
    pub fn script(&self) -> Vec<(&'static str, Role)> {
        self.steps
            .iter()
            .filter_map(|s| s.recognised.map(|a| (a, s.actor)))
            .collect()
    }
}

/// The smallest outlier rate [`recognise`] uses: ε/3 = 1e-9, one demonstration the model
/// finds impossible costs ln 1e-9 and no more.
const LEAST_OUTLIER_RATE: f64 = 3e-9;

/// Σ_i ln((1 − ε) P_i(A) + ε/3) for each action A, over the posteriors P_i of the
/// demonstrations: each one explained by the model with probability 1 − ε, or an outlier
/// that says nothing about the action.
pub fn outlier_log_scores(posteriors: &[[f64; 3]], eps: f64) -> [f64; 3] {
    let mut scores = [0.0; 3];
    for p in posteriors {
        for (s, p) in scores.iter_mut().zip(p) {
            *s += ((1.0 - eps) * p + eps / 3.0).ln();
        }
    }
    scores
}

/// Recognises every step of a concept from its demonstrations: the acting object is the one
/// that moved most, and the action maximises Σ_i ln((1 − ε) P(A | O_t^i, E_t^i) + ε/3), the
/// paper's product of posteriors with each demonstration an outlier (a hand that slipped, a
/// reading the model cannot explain) at rate ε. `outlier_rate` is ε: the learned model's
/// error rate on its held-out trials ([`affordance::Accuracy::error_rate`]). With ε near 0,
/// one demonstration the model finds impossible vetoes an action that the others agree on.
pub fn recognise(
    model: &Model,
    d: &Demonstrations,
    outlier_rate: f64,
) -> Result<Recognition, ExperimentError> {
    let eps = outlier_rate.clamp(LEAST_OUTLIER_RATE, 1.0);
    let n_steps = d.demos.iter().map(|x| x.steps.len()).min().unwrap_or(0);
    let mut steps = Vec::new();
    for t in 0..n_steps {
        let records: Vec<&StepRecord> = d.demos.iter().map(|x| &x.steps[t]).collect();
        let moved = |role: Role| {
            records
                .iter()
                .map(|r| r.effects.disp[r.index[role]].delta.norm())
                .sum::<f64>()
        };
        let actor: Role = if moved(1) > moved(0) { 1 } else { 0 };
        let posteriors = records
            .iter()
            .map(|r| {
                model.posterior(&affordance::observation(
                    &r.before,
                    &r.effects,
                    r.index[actor],
                    r.index[1 - actor],
                ))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let log_scores = outlier_log_scores(&posteriors, eps);
        let best = (0..3).fold(0, |b, i| if log_scores[i] > log_scores[b] { i } else { b });
        // Not recognised when the model finds every action impossible in every demonstration.
        let recognised = (log_scores[best] > records.len() as f64 * (eps / 3.0).ln() + 1e-9)
            .then_some(ACTIONS[best]);
        steps.push(StepRecognition {
            truth: records[0].truth,
            true_actor: records[0].true_actor,
            actor,
            recognised,
            log_scores,
        });
    }
    Ok(Recognition {
        concept: d.concept,
        steps,
    })
}
