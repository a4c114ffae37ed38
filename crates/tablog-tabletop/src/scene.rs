//! Scenes from facts: a program's `scene_object/4` and `scene_option/2` facts → [`Scene`].
//!
//! - `scene_object(Name, Shape, X, Y)`: an object resting upright at (X, Y) cm; Shape is
//!   `cube` or `cylinder` (the paper's `sq` and `cyl` are accepted too). Names must differ
//!   and objects may not overlap.
//! - `scene_option(seed, N)` (integer, default 0), `scene_option(action_noise, K)` (scale of
//!   the robot's action noise, default 0 = none, 1 = ±1 cm / ±3 mm / ±10 % / ±5°),
//!   `scene_option(perception_noise, Sigma)` (Gaussian position noise in cm, default 0).
//!
//! The facts are solved through the engine, so they may come from a consulted file or rules,
//! but they must be deterministic.

use tablog_core::diagnostics::{Diagnostic, ErrorClass};
use tablog_core::ground::builtins::Builtins;
use tablog_core::ground::engine::{Engine, Halt};
use tablog_core::ground::heap::TermRef;
use tablog_core::ir::program::Program;
use tablog_core::ir::term::{Cell, PredKey};
use tablog_sim::world::World;
use tablog_sim::{Object, Shape, State};

/// A loaded scene: the initial state and the noise settings.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub state: State,
    pub seed: u64,
    pub action_noise: f32,
    pub sensor_sigma_cm: f64,
}

/// The solutions of `name(V1, ..., Vn)` as rows of dereferenced cells; None if undefined.
fn facts(e: &mut Engine, name: &str, arity: u32) -> Result<Option<Vec<Vec<Cell>>>, Halt> {
    let Some(f) = e.prog.interner.lookup(name) else {
        return Ok(None);
    };
    if !e.prog.is_defined(PredKey { name: f, arity }) {
        return Ok(None);
    }
    let m = e.heap.mark();
    let vars: Vec<TermRef> = (0..arity).map(|_| e.heap.new_var()).collect();
    let goal = e.heap.compound(f, &vars);
    let mut rows = Vec::new();
    let r = e.all_solutions(goal, &mut |e, lits| {
        if !lits.is_empty() {
            return Err(e.error(
                ErrorClass::UnsupportedFeature,
                "tablog::tabletop::probabilistic_scene",
                format!("{name}/{arity} facts must be deterministic"),
            ));
        }
        rows.push(vars.iter().map(|&v| e.heap.cell(e.heap.deref(v))).collect());
        Ok(())
    });
    e.heap.undo(m);
    r?;
    Ok(Some(rows))
}

fn number(c: Cell) -> Option<f64> {
    match c {
        Cell::Int(i) => Some(i as f64),
        Cell::Float(x) => Some(x),
        _ => None,
    }
}

fn scene_error(e: &Engine, message: String) -> Halt {
    e.error(ErrorClass::InvalidValue, "tablog::tabletop::scene", message)
}

/// Loads the scene of the engine's program.
pub fn load(e: &mut Engine) -> Result<Scene, Halt> {
    let Some(rows) = facts(e, "scene_object", 4)? else {
        let d = Diagnostic::new(ErrorClass::UnknownClause, "tablog::tabletop::no_scene", "the tabletop has no scene: no scene_object/4 facts")
            .at(e.here(), "a tabletop builtin is called here")
            .help("add facts `scene_object(Name, cube|cylinder, X, Y).` (cm), or consult a scene file such as examples/scene.pl");
        return Err(Halt::Error(Box::new(d)));
    };
    let mut state = State::default();
    for row in rows {
        let (Cell::Atom(n), Cell::Atom(s)) = (row[0], row[1]) else {
            return Err(scene_error(
                e,
                "scene_object(Name, Shape, X, Y): Name and Shape must be atoms".into(),
            ));
        };
        let name = e.name(n).to_string();
        let Some(shape) = Shape::parse(e.name(s)) else {
            return Err(scene_error(
                e,
                format!("unknown shape `{}` (expected cube or cylinder)", e.name(s)),
            ));
        };
        let (Some(x), Some(y)) = (number(row[2]), number(row[3])) else {
            return Err(scene_error(
                e,
                format!("scene_object({name}, ...): X and Y must be numbers (cm)"),
            ));
        };
        if !(x.is_finite() && y.is_finite() && x.abs() <= 45.0 && (-25.0..=45.0).contains(&y)) {
            return Err(scene_error(e, format!("scene_object({name}, ...): ({x}, {y}) cm is off the table (x in -45..45, y in -25..45)")));
        }
        if state.index_of(&name).is_some() {
            return Err(scene_error(
                e,
                format!("two scene objects are named `{name}`"),
            ));
        }
        state.objects.push(Object::resting(
            &name,
            shape,
            (x / 100.0) as f32,
            (y / 100.0) as f32,
            0.0,
        ));
    }
    if let Some(&(i, j)) = World::from_state(&state).overlapping().first() {
        return Err(scene_error(
            e,
            format!(
                "scene objects `{}` and `{}` overlap",
                state.objects[i].name, state.objects[j].name
            ),
        ));
    }
    let mut scene = Scene {
        state,
        seed: 0,
        action_noise: 0.0,
        sensor_sigma_cm: 0.0,
    };
    for row in facts(e, "scene_option", 2)?.unwrap_or_default() {
        let key = match row[0] {
            Cell::Atom(k) => e.name(k).to_string(),
            _ => String::new(),
        };
        match (key.as_str(), row[1], number(row[1])) {
            ("seed", Cell::Int(i), _) if i >= 0 => scene.seed = i as u64,
            ("action_noise", _, Some(k)) if (0.0..=10.0).contains(&k) => scene.action_noise = k as f32,
            ("perception_noise", _, Some(s)) if (0.0..=10.0).contains(&s) => scene.sensor_sigma_cm = s,
            _ => {
                return Err(scene_error(
                    e,
                    format!("bad scene_option for `{key}`: expected seed (integer >= 0), action_noise (0..10) or perception_noise (cm, 0..10)"),
                ))
            }
        }
    }
    Ok(scene)
}

/// Loads the scene of a program outside grounding (for `tablog sim`).
pub fn from_program(program: &Program) -> Result<Scene, Vec<Diagnostic>> {
    let mut engine = Engine::new(program, Builtins::standard().with(crate::extension()));
    load(&mut engine).map_err(|h| match h {
        Halt::Error(d) => vec![*d],
        Halt::Commit(_) => vec![Diagnostic::new(
            ErrorClass::UserError,
            "tablog::tabletop::scene",
            "unexpected commit while loading the scene",
        )],
    })
}
