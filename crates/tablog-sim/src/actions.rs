//! The robot's motor actions: (state, action, noise) → [`Outcome`].
//!
//! Each action is a scripted trajectory of straight hand moves aimed at the main object, run
//! in a world rebuilt from the state; afterwards the hand parks and the objects settle.
//! - `tap(O)`: the hand's face moves right-to-left (−x) at 0.4 m/s, 2 cm above the table,
//!   from 5 cm right of O's right side to 4 cm past that side, then lifts.
//! - `push(O)`: the hand, turned 90°, moves away from the robot (+y) at 0.1 m/s from 5 cm in
//!   front of O's near side to 6 cm past it, backs off 3 cm and lifts.
//! - `grasp(O)`: the hand comes down on O, grips it (a kinematic carry), lifts it 8 cm at
//!   0.2 m/s, moves 10 cm right and 10 cm away at 0.2 m/s, lowers it at 0.15 m/s to 4 mm above
//!   the table, lets go and lifts.
//!   Preconditions: nothing rests on O, and nothing stands under the hand at the grip.
//! - `insert(O, Shape)`: a new object is put down at [`INSERT_AT`] (the paper's concepts start
//!   by inserting an object); the spot must be free.
//!
//! Optional [`Noise`] jitters the start point (±1 cm sideways), the height (±3 mm), the speed
//! (±10 %) and the direction (±5°) of tap and push, and the drop point of grasp (±1 cm).

use super::rng::Rng;
use super::world::{World, DT, HAND_HALF, PARK};
use super::{Object, Shape, SimError, State};
use rapier3d::math::{Pose, Rotation, Vector};
use std::fmt;
use std::str::FromStr;

/// Where `insert` puts a new object (m): on the centre line, 12 cm in front of the origin.
pub const INSERT_AT: [f32; 2] = [0.0, -0.12];

#[derive(Clone, Debug, PartialEq)]
pub enum Action {
    Tap(String),
    Push(String),
    Grasp(String),
    Insert(String, Shape),
}

impl Action {
    /// The action's main object.
    pub fn object(&self) -> &str {
        match self {
            Action::Tap(o) | Action::Push(o) | Action::Grasp(o) | Action::Insert(o, _) => o,
        }
    }

    pub fn verb(&self) -> &'static str {
        match self {
            Action::Tap(_) => "tap",
            Action::Push(_) => "push",
            Action::Grasp(_) => "grasp",
            Action::Insert(..) => "insert",
        }
    }
}

impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Action::Insert(o, s) => write!(f, "insert({o}, {s})"),
            a => write!(f, "{}({})", a.verb(), a.object()),
        }
    }
}

/// Parses `tap(o1)`, `push(o1)`, `grasp(o1)`, `insert(o3, cube)` (spaces allowed).
impl FromStr for Action {
    type Err = SimError;
    fn from_str(text: &str) -> Result<Action, SimError> {
        let bad = || SimError::BadAction(text.to_string());
        let s = text.trim();
        let open = s.find('(').ok_or_else(bad)?;
        let inner = s
            .strip_suffix(')')
            .ok_or_else(bad)?
            .get(open + 1..)
            .ok_or_else(bad)?;
        let args: Vec<&str> = inner.split(',').map(str::trim).collect();
        let name_ok = |a: &str| !a.is_empty() && a.chars().all(|c| c.is_alphanumeric() || c == '_');
        if !args.iter().all(|a| name_ok(a)) {
            return Err(bad());
        }
        match (s[..open].trim(), args.as_slice()) {
            ("tap", [o]) => Ok(Action::Tap(o.to_string())),
            ("push", [o]) => Ok(Action::Push(o.to_string())),
            ("grasp", [o]) => Ok(Action::Grasp(o.to_string())),
            ("insert", [o, shape]) => Ok(Action::Insert(
                o.to_string(),
                Shape::parse(shape).ok_or_else(bad)?,
            )),
            _ => Err(bad()),
        }
    }
}

/// Amplitudes of the action noise; all zero means the scripted trajectories exactly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noise {
    /// Sideways start offset, uniform in ±lateral (m).
    pub lateral: f32,
    /// Height offset, uniform in ±height (m).
    pub height: f32,
    /// Relative speed change, uniform in ±speed.
    pub speed: f32,
    /// Direction change, uniform in ±direction (radians).
    pub direction: f32,
}

impl Noise {
    pub const NONE: Noise = Noise {
        lateral: 0.0,
        height: 0.0,
        speed: 0.0,
        direction: 0.0,
    };

    /// The default robot noise scaled by `k` (1.0: ±1 cm, ±3 mm, ±10 %, ±5°).
    pub fn scaled(k: f32) -> Noise {
        Noise {
            lateral: 0.01 * k,
            height: 0.003 * k,
            speed: 0.1 * k,
            direction: 5f32.to_radians() * k,
        }
    }
}

/// The jitter drawn for one action.
#[derive(Clone, Copy, Debug, Default)]
struct Jitter {
    lateral: f32,
    height: f32,
    speed: f32,
    direction: f32,
}

impl Jitter {
    fn draw(noise: &Noise, rng: &mut Rng) -> Jitter {
        let mut sym = |a: f32| {
            if a == 0.0 {
                0.0
            } else {
                rng.uniform(-f64::from(a), f64::from(a)) as f32
            }
        };
        Jitter {
            lateral: sym(noise.lateral),
            height: sym(noise.height),
            speed: sym(noise.speed),
            direction: sym(noise.direction),
        }
    }
}

/// What an action did.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub action: Action,
    pub before: State,
    pub after: State,
    /// The hand's waypoints while working (m), from its start pose to its last move.
    pub hand_path: Vec<[f32; 3]>,
    /// Object pairs (indices into `after`, i < j) in contact at some step of the action.
    pub contacts: Vec<(usize, usize)>,
    /// Object pairs (indices into `before`, i < j) already touching before the action.
    pub touching_before: Vec<(usize, usize)>,
    pub steps: usize,
}

/// Executes `action` on `state`. `rng` supplies the noise when `noise` is not [`Noise::NONE`].
pub fn execute(
    state: &State,
    action: &Action,
    noise: &Noise,
    rng: &mut Rng,
) -> Result<Outcome, SimError> {
    let jitter = Jitter::draw(noise, rng);
    if let Action::Insert(name, shape) = action {
        return insert(state, action, name, *shape);
    }
    let target = state
        .index_of(action.object())
        .ok_or_else(|| SimError::UnknownObject(action.object().to_string()))?;
    let mut world = World::from_state(state);
    let touching_before = world.touching();
    let mut path = Vec::new();
    match action {
        Action::Tap(_) => strike(
            &mut world,
            &state.objects[target],
            Vector::new(-1.0, 0.0, 0.0),
            0.4,
            0.04,
            0.0,
            &jitter,
            &mut path,
        ),
        Action::Push(_) => strike(
            &mut world,
            &state.objects[target],
            Vector::new(0.0, 1.0, 0.0),
            0.1,
            0.06,
            0.03,
            &jitter,
            &mut path,
        ),
        Action::Grasp(_) => grasp(&mut world, state, target, action, &jitter, &mut path)?,
        Action::Insert(..) => unreachable!("handled above"),
    }
    world.jump_hand(Pose::from_translation(vec3(PARK)));
    world.settle();
    let contacts = world.take_contacts().into_iter().collect();
    Ok(Outcome {
        action: action.clone(),
        before: state.clone(),
        after: world.state(),
        hand_path: path,
        contacts,
        touching_before,
        steps: world.steps,
    })
}

fn vec3(a: [f32; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

/// How far the object reaches from its centre along the planar unit direction `u`.
fn extent_along(o: &Object, u: Vector) -> f32 {
    match o.shape {
        Shape::Cylinder => o.shape.half_width(),
        Shape::Cube => {
            let (s, c) = o.yaw().sin_cos();
            let h = o.shape.half_width();
            h * (u.x * c + u.y * s).abs() + h * (-u.x * s + u.y * c).abs()
        }
    }
}

/// Moves the hand in a straight line to `to` at `speed` (m/s), one physics step at a time.
fn move_hand(world: &mut World, to: Pose, speed: f32, path: &mut Vec<[f32; 3]>) {
    let from = world.hand_pose();
    let dist = (to.translation - from.translation).length();
    let n = ((dist / (speed * DT)).ceil() as usize).max(1);
    for i in 1..=n {
        let t = i as f32 / n as f32;
        world.step_hand(Pose::from_parts(
            from.translation.lerp(to.translation, t),
            from.rotation.slerp(to.rotation, t),
        ));
    }
    let p = to.translation;
    path.push([p.x, p.y, p.z]);
}

/// Tap and push: the striking face sweeps along `dir` through the object, from 5 cm before
/// its near side to `past` beyond it, then optionally backs off and lifts.
#[allow(clippy::too_many_arguments)]
fn strike(
    world: &mut World,
    o: &Object,
    dir: Vector,
    speed: f32,
    past: f32,
    back_off: f32,
    j: &Jitter,
    path: &mut Vec<[f32; 3]>,
) {
    let u = Rotation::from_rotation_z(j.direction) * dir;
    let side = Vector::new(-u.y, u.x, 0.0);
    let centre = Vector::new(o.pos[0], o.pos[1], 0.0);
    let ext = extent_along(o, u);
    let z = Vector::new(0.0, 0.0, 0.02 + j.height);
    // The hand's centre sits half its thickness behind the face.
    let face_to_centre = -u * HAND_HALF[0];
    let start = centre - u * (ext + 0.05) + side * j.lateral + z + face_to_centre;
    let end = centre - u * (ext - past) + side * j.lateral + z + face_to_centre;
    let rot = Rotation::from_rotation_z(u.y.atan2(u.x));
    world.jump_hand(Pose::from_parts(start, rot));
    path.push([start.x, start.y, start.z]);
    let v = speed * (1.0 + j.speed);
    move_hand(world, Pose::from_parts(end, rot), v, path);
    let mut at = end;
    if back_off > 0.0 {
        at -= u * back_off;
        move_hand(world, Pose::from_parts(at, rot), v, path);
    }
    move_hand(
        world,
        Pose::from_parts(at + Vector::new(0.0, 0.0, 0.1), rot),
        0.2,
        path,
    );
}

fn fail(action: &Action, reason: String) -> SimError {
    SimError::ActionFailed {
        action: action.to_string(),
        reason,
    }
}

/// Planar overlap test of two footprints with centres `a`, `b` (m): circles of the objects'
/// bounding radii, shrunk a little so that objects merely side by side do not count.
fn footprints_overlap(a: &Object, b: &Object, margin: f32) -> bool {
    let r = |o: &Object| match o.shape {
        Shape::Cube => o.shape.half_width() * std::f32::consts::SQRT_2,
        Shape::Cylinder => o.shape.half_width(),
    };
    let d = ((a.pos[0] - b.pos[0]).powi(2) + (a.pos[1] - b.pos[1]).powi(2)).sqrt();
    d < r(a) + r(b) - margin
}

fn grasp(
    world: &mut World,
    state: &State,
    target: usize,
    action: &Action,
    j: &Jitter,
    path: &mut Vec<[f32; 3]>,
) -> Result<(), SimError> {
    let o = &state.objects[target];
    let top = o.pos[2] + o.shape.half_height();
    for (i, other) in state.objects.iter().enumerate() {
        if i == target {
            continue;
        }
        if footprints_overlap(o, other, 0.005)
            && other.pos[2] - other.shape.half_height() > top - 0.005
        {
            return Err(fail(
                action,
                format!("`{}` rests on `{}`", other.name, o.name),
            ));
        }
        // The gripping hand covers ±1 cm × ±3.5 cm around the object's centre.
        let near_x = (other.pos[0] - o.pos[0]).abs() < HAND_HALF[0] + other.shape.half_width();
        let near_y = (other.pos[1] - o.pos[1]).abs() < HAND_HALF[1] + other.shape.half_width();
        if near_x && near_y && other.pos[2] + other.shape.half_height() > top {
            return Err(fail(
                action,
                format!("`{}` is in the way of the hand", other.name),
            ));
        }
    }
    let centre = Vector::new(o.pos[0], o.pos[1], 0.0);
    let grip_z = top + HAND_HALF[2] + 0.001;
    let above = centre + Vector::new(0.0, 0.0, grip_z + 0.08);
    // The descent through empty air is not stepped (the preconditions say nothing is there):
    // the hand appears 1 cm above its grip and comes down the rest of the way.
    path.push([above.x, above.y, above.z]);
    world.jump_hand(Pose::from_translation(
        centre + Vector::new(0.0, 0.0, grip_z + 0.01),
    ));
    move_hand(
        world,
        Pose::from_translation(centre + Vector::new(0.0, 0.0, grip_z)),
        0.1,
        path,
    );
    world.attach(target);
    let lifted = centre + Vector::new(0.0, 0.0, grip_z + 0.08);
    move_hand(world, Pose::from_translation(lifted), 0.2, path);
    let shift = Vector::new(0.10 + j.lateral, 0.10 + j.direction * 0.1, 0.0);
    move_hand(world, Pose::from_translation(lifted + shift), 0.2, path);
    // Lower until the object's bottom is 4 mm above the table.
    let drop = centre
        + shift
        + Vector::new(
            0.0,
            0.0,
            grip_z - (o.pos[2] - o.shape.half_height()) + 0.004,
        );
    move_hand(world, Pose::from_translation(drop), 0.15, path);
    world.release();
    move_hand(
        world,
        Pose::from_translation(drop + Vector::new(0.0, 0.0, 0.02)),
        0.2,
        path,
    );
    Ok(())
}

fn insert(state: &State, action: &Action, name: &str, shape: Shape) -> Result<Outcome, SimError> {
    if state.index_of(name).is_some() {
        return Err(SimError::DuplicateObject(name.to_string()));
    }
    let new = Object::resting(name, shape, INSERT_AT[0], INSERT_AT[1], 0.0);
    if let Some(o) = state
        .objects
        .iter()
        .find(|o| footprints_overlap(o, &new, -0.003))
    {
        return Err(fail(
            action,
            format!("the insertion spot is taken by `{}`", o.name),
        ));
    }
    let mut next = state.clone();
    next.objects.push(new);
    let mut world = World::from_state(&next);
    let old = state.objects.len();
    let touching_before = world
        .touching()
        .into_iter()
        .filter(|&(_, j)| j < old)
        .collect();
    world.settle();
    let contacts = world.take_contacts().into_iter().collect();
    Ok(Outcome {
        action: action.clone(),
        before: state.clone(),
        after: world.state(),
        hand_path: Vec::new(),
        contacts,
        touching_before,
        steps: world.steps,
    })
}
