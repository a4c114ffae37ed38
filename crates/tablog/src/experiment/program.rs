//! Stage 4a: concept models + a perceived state + a perceived goal → the DTProbLog planning
//! program of one step (`tablog dt` solves it).
//!
//! The program holds the concept models of the [`Setting`], the perceived state as step 0
//! (`pos(O, X, Y, 0)`, shapes, the objects still to bring in), one decision AD per step of the
//! lookahead (`?::nextTo(o3,o1,1); ...`) and the rewards on the state where the lookahead (or
//! the run) ends. Both settings reward, per goal pair and per object seen from the insertion
//! spot, 10 for the goal's distance cluster and 10 for its sector, 3 for an adjacent one
//! (sectors wrap), and −100 for an undefined state. The metric setting adds 10 when B's offset
//! from A is within 5 cm of the goal's and −30 when both are on the table and it is not; the
//! paper setting rewards relations only.

use super::concept_model::{self, spot, ConceptModel, Interactions};
use super::concepts::{relation, Concept};
use super::Setting;
use nalgebra::Vector2;
use std::fmt::{self, Write};
use tablog_sim::perception::Percepts;
use tablog_sim::Shape;

/// The initial scene's objects (cm); shapes are drawn per goal.
pub const INITIAL: [(&str, [f64; 2]); 2] = [("o1", [0.0, -4.0]), ("o2", [8.0, -1.0])];
/// Names of the objects brought in, in order.
pub const NEW: [&str; 2] = ["o3", "o4"];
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

/// Reward weights.
const EXACT: f64 = 10.0;
const ADJACENT: f64 = 3.0;
/// Reward for a pair whose offset is within [`PLACED_CM`] of the goal's (metric setting).
const CLOSE: f64 = 10.0;
const UNDEFINED: f64 = -100.0;
/// Penalty for a goal pair of objects on the table that is not within [`PLACED_CM`] of its goal
/// offset where the lookahead ends (metric setting): as much as the pair could earn ([`EXACT`]
/// twice and [`CLOSE`]). Pairs of objects not yet brought in count neither way, so a
/// one-concept lookahead moves a misplaced object before it inserts the last one (which ends
/// the run): without it, inserting paid at once and the object left to move stayed where it
/// was (chosen on seed 1).
const LOST: f64 = -(2.0 * EXACT + CLOSE);

/// What the planner sees of the scene: the perceived objects.
pub fn on_table(seen: &Percepts) -> Vec<String> {
    seen.objects.iter().map(|o| o.name.clone()).collect()
}

/// The next object to bring in, given the objects on the table.
pub fn next_new(on_table: &[String]) -> Option<&'static str> {
    NEW.iter()
        .copied()
        .find(|n| !on_table.iter().any(|o| o == n))
}

/// Every concept instance applicable in form (right objects on the table).
pub fn candidates(names: &[String]) -> Vec<Step> {
    let mut out = Vec::new();
    for c in Concept::ALL {
        if c.inserts() {
            if let Some(n) = next_new(names) {
                out.extend(names.iter().map(|o2| Step {
                    concept: c,
                    objects: [n.to_string(), o2.clone()],
                }));
            }
        } else {
            for a in names {
                out.extend(names.iter().filter(|b| *b != a).map(|b| Step {
                    concept: c,
                    objects: [a.clone(), b.clone()],
                }));
            }
        }
    }
    out
}

/// Concept instances that may apply at a later step of the lookahead (objects not yet
/// brought in included; the preconditions sort them out).
fn later_candidates(on_table: &[String]) -> Vec<Step> {
    let absent: Vec<&str> = NEW
        .iter()
        .copied()
        .filter(|n| !on_table.iter().any(|o| o == n))
        .collect();
    let mut names: Vec<String> = on_table.to_vec();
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
/// ends (after the last step, or after the concept that brings in the last object). `goal`
/// is the robot's perception of the goal configuration.
pub fn planning_program(
    models: &[ConceptModel],
    interactions: &Interactions,
    setting: Setting,
    seen: &Percepts,
    goal: &Percepts,
    shapes: &[Shape; 4],
    horizon: usize,
) -> String {
    let mut p = concept_model::program(models, interactions, setting);
    for c in 1..=horizon {
        let _ = writeln!(p, "step({c}).");
    }
    write_perceived(&mut p, seen, shapes);
    write_decisions(&mut p, &on_table(seen), horizon);
    write_end_state(&mut p, horizon, setting);
    // Every pair of the goal, and each object seen from the insertion spot (the robot's one
    // landmark: it tells a row on the left from a column in front, and success is judged on
    // places, which the relations between the objects alone leave free to shift).
    let mut pairs: Vec<(String, Vector2<f64>, String, Vector2<f64>)> = Vec::new();
    for (i, a) in goal.objects.iter().enumerate() {
        pairs.push(("spot".into(), spot(), a.name.clone(), a.xy));
        for b in &goal.objects[i + 1..] {
            pairs.push((a.name.clone(), a.xy, b.name.clone(), b.xy));
        }
    }
    for (x, pa, y, pb) in &pairs {
        write_pair_rewards(&mut p, setting, x, *pa, y, *pb);
    }
    p
}

/// The shape the program gives object `name` (o1, o2, o3, o4 in order).
pub fn shape_of(shapes: &[Shape; 4], name: &str) -> Shape {
    let i = INITIAL
        .iter()
        .map(|(n, _)| *n)
        .chain(NEW)
        .position(|n| n == name)
        .unwrap_or(0);
    shapes[i]
}

/// The perceived state (step 0): positions and shapes, and the objects still to bring in.
fn write_perceived(p: &mut String, seen: &Percepts, shapes: &[Shape; 4]) {
    p.push_str("\n% The perceived state (step 0) and the objects still to bring in.\n");
    for o in &seen.objects {
        let _ = writeln!(
            p,
            "pos({}, {:.2}, {:.2}, 0). shape({}, {}).",
            o.name,
            o.xy.x + 0.0,
            o.xy.y + 0.0,
            o.name,
            o.shape.name()
        );
    }
    let names = on_table(seen);
    let present = |n: &str| names.iter().any(|o| o == n);
    for (k, n) in NEW.iter().enumerate() {
        if !present(n) {
            let _ = writeln!(p, "shape({n}, {}).", shape_of(shapes, n).name());
        }
        let _ = writeln!(p, "new_object({n}, {}).", k + 1);
    }
    let _ = writeln!(
        p,
        "new_objects({}). brought(0, {}).",
        NEW.len(),
        NEW.iter().filter(|n| present(n)).count()
    );
}

/// One decision AD per step: the applicable concept instances.
fn write_decisions(p: &mut String, on_table: &[String], horizon: usize) {
    p.push_str("\n% One concept per step.\n");
    for c in 1..=horizon {
        let steps = if c == 1 {
            candidates(on_table)
        } else {
            later_candidates(on_table)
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
fn write_end_state(p: &mut String, horizon: usize, setting: Setting) {
    p.push_str("\n% Rewards: the goal's relations in the state where the run ends.\n");
    let _ = writeln!(
        p,
        "endstep(C) :- step(C), live(C), ended(C).\nendstep({horizon}) :- \\+ ended({horizon})."
    );
    p.push_str(
        "% rel/5 is called with the cell free: one table per pair of objects then serves every cell\n\
         % asked about (a call per cell would enumerate every pair of predicted places again).\n\
         final(A, B, D, R) :- endstep(C), rel(A, B, D0, R0, C), D = D0, R = R0.\n\
         undefined_live(C) :- undefined(C), live(C).\n",
    );
    if setting == Setting::Metric {
        p.push_str(
            "on_table(spot, C) :- endstep(C).\non_table(O, C) :- endstep(C), pos(O, _, _, 0).\n\
             on_table(O, C) :- endstep(C), new_object(O, K), brought(C, B), K =< B.\n",
        );
        let _ = writeln!(
            p,
            "% The finest relation: B's offset from A within {PLACED_CM} cm of the goal's offset (GX, GY).\n\
             final_close(A, B, GX, GY) :- endstep(C), offset(A, B, X, Y, C),\n    \
             (X - GX) * (X - GX) + (Y - GY) * (Y - GY) < {}.",
            PLACED_CM * PLACED_CM
        );
    }
    for c in 1..=horizon {
        let _ = writeln!(p, "utility(undefined_live({c}), {UNDEFINED}).");
    }
}

/// The rewards of one goal pair: B (`y`, at `pb` in the goal) seen from A (`x`, at `pa`).
fn write_pair_rewards(
    p: &mut String,
    setting: Setting,
    x: &str,
    pa: Vector2<f64>,
    y: &str,
    pb: Vector2<f64>,
) {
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
    if setting == Setting::Metric {
        let g = pb - pa;
        let _ = writeln!(
            p,
            "goal_close({x},{y}) :- final_close({x}, {y}, {:.2}, {:.2}).\nutility(goal_close({x},{y}), {CLOSE}).\n\
             lost({x},{y}) :- endstep(C), on_table({x}, C), on_table({y}, C), \\+ goal_close({x},{y}).\nutility(lost({x},{y}), {LOST}).",
            g.x + 0.0,
            g.y + 0.0
        );
    }
}
