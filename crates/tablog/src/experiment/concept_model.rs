//! Stage 3: demonstrations + recognised scripts → concept models, and their ProbLog text.
//!
//! A [`ConceptModel`] holds what the demonstrations agree on. Preconditions: the properties of
//! the concept's start state that are equal in all N demonstrations (the relation of O2 seen
//! from O1, where O1 stands at the insertion `spot` for an inserting concept, and each
//! object's shape). Postconditions: the N demonstrated effects, equally likely, each as the
//! displacement of O1 (from the spot, for an inserting concept) and of O2. [`ConceptModel::rules`]
//! writes them with a concept sequence number C over the state `pos(O, X, Y, C)` (cm) from
//! which the relations `rel(A, B, D, R, C)` (B seen from A: distance cluster D, sector R) are
//! read exactly as perception reads them:
//!
//! ```text
//! pre(nextTo, O1, O2, C) :- new(O1, C), object(O2, C), rel(spot, O2, PD, PR, C), PD = 3, PR = 3.
//! 0.2::effect(nextTo, 1, O1, O2, C2); ... :- nextTo(O1, O2, C2), C1 is C2 - 1, pre(nextTo, O1, O2, C1).
//! undefined(C2) :- nextTo(O1, O2, C2), C1 is C2 - 1, \+ pre(nextTo, O1, O2, C1).
//! ```
//!
//! Under perception noise the relation is tested with the camera's margin instead
//! (`offset(spot, O2, X, Y, C), dist_within(X, Y, 3, 2.33), sector_within(X, Y, 3, 2.33)`,
//! [`precondition_margin`]), and an object whose demonstrated displacements are the camera's
//! noise around rest keeps its place ([`moved_in_demonstrations`]).
//!
//! Objects outside the concept (`notinC`) interact through the learned affordance model: at
//! each basic action t of the concept, a bystander X is hit with the model's probability that
//! a secondary object moves, P(dispMag(sec) >= 3 | handMotion(A_t), initRelDist, initRelOri) (a move of 3 cm or more,
//! the camera's false alarms taken out), for X's relation to the acting object there (its place from the demonstrations), and a hit
//! moves it by the mean displacement of moved secondary objects under A_t in the exploration
//! data ([`Interactions`], from the affordance stage).
//!
//! Predicted positions are kept on a 1 cm grid (`X is round(BX + DX)`): outcomes that differ by
//! less than the grid share one state, so the states reachable in a few concepts stay few
//! (measured in docs/benchmarks.md, "Design measurements").

use super::concepts::{
    relation, Concept, Demo, Demonstrations, Recognition, Role, StepRecognition, DEMO_NAMES,
};
use super::Setting;
use nalgebra::Vector2;
use std::fmt::Write;
use tablog_sim::actions::INSERT_AT;
use tablog_sim::perception::{Displacement, Percepts};
use tablog_sim::{Object, Shape, State};

mod paper;

/// Built by the affordance stage ([`super::affordance::interactions`]) and written into the
/// concept program by [`program`]; re-exported for callers that name it from here.
pub use super::affordance::Interactions;

/// Shared rules: relations read off positions, the frame, and the run's bookkeeping.
pub const GEOMETRY: &str = "\
% Relations read off positions (cm), as perception reads them: distance clusters split at 6,
% 10, 14 cm; 8 sectors of 45 degrees centred on the axes (1 right, 3 away, 5 left, 7 near).
dist_cluster(L, 1) :- L < 6.
dist_cluster(L, 2) :- L >= 6, L < 10.
dist_cluster(L, 3) :- L >= 10, L < 14.
dist_cluster(L, 4) :- L >= 14.
vec_rel(X, Y, D, R) :- L is sqrt(X * X + Y * Y), dist_cluster(L, D),
    T is atan2(Y, X) * 180 / pi + 382.5, R is 1 + floor(T - 360 * floor(T / 360)) // 45.
rel(A, B, D, R, C) :- pos(A, AX, AY, C), pos(B, BX, BY, C), A \\== B,
    X is BX - AX, Y is BY - AY, vec_rel(X, Y, D, R).
rel(spot, B, D, R, C) :- spot(SX, SY), pos(B, BX, BY, C), X is BX - SX, Y is BY - SY, vec_rel(X, Y, D, R).
object(X, C) :- pos(X, _, _, C).
% B's offset (X, Y) from A (cm).
offset(A, B, X, Y, C) :- pos(A, AX, AY, C), pos(B, BX, BY, C), A \\== B, X is BX - AX, Y is BY - AY.
offset(spot, B, X, Y, C) :- spot(SX, SY), pos(B, BX, BY, C), X is BX - SX, Y is BY - SY.
% A relation the camera cannot tell from the offset (X, Y): within M cm of distance cluster D,
% or of sector R (preconditions under perception noise, ConceptModel::margin_cm).
dist_within(X, Y, 1, M) :- sqrt(X * X + Y * Y) < 6 + M.
dist_within(X, Y, 2, M) :- L is sqrt(X * X + Y * Y), L >= 6 - M, L < 10 + M.
dist_within(X, Y, 3, M) :- L is sqrt(X * X + Y * Y), L >= 10 - M, L < 14 + M.
dist_within(X, Y, 4, M) :- sqrt(X * X + Y * Y) >= 14 - M.
sector_within(X, Y, R, M) :- T is atan2(Y, X) * 180 / pi - (R - 1) * 45 + 180,
    Gap is abs(T - 360 * floor(T / 360) - 180) - 22.5, sector_gap_within(Gap, X, Y, M).
sector_gap_within(Gap, _, _, _) :- Gap =< 0.
sector_gap_within(Gap, X, Y, M) :- Gap > 0, Gap < 90, sqrt(X * X + Y * Y) * sin(Gap * pi / 180) =< M.
notinC(X, O1, O2, C) :- object(X, C), X \\== O1, X \\== O2.
% Frame: a step at which no concept is chosen changes nothing.
pos(X, PX, PY, C2) :- step(C2), \\+ acted(C2), C1 is C2 - 1, pos(X, PX, PY, C1).
% Objects brought in: new(O, C) when O is the next one after C concepts; the run ends with
% the concept that brings in the last one.
brought(C2, K) :- step(C2), C1 is C2 - 1, brought(C1, K0), inserting(C2), K is K0 + 1.
brought(C2, K) :- step(C2), C1 is C2 - 1, brought(C1, K), \\+ inserting(C2).
new(O, C) :- new_object(O, K), brought(C, B), K =:= B + 1.
ended(C) :- brought(C, K), new_objects(N), K >= N.
live(C2) :- step(C2), C1 is C2 - 1, \\+ ended(C1).
";

/// Shared rules of the metric setting.
const METRIC_RULES: &str = "\
% A bystander hit at a basic action moves by the typical push of that action (hs = 0 if not).
hs(X, Concept, T, C2, DX, DY) :- hit(X, Concept, T, C2), step_action(Concept, T, A), push_shift(A, DX, DY).
hs(X, Concept, T, C2, 0.0, 0.0) :- \\+ hit(X, Concept, T, C2).
";

/// One basic action of a concept as the robot will execute it.
#[derive(Clone, Debug)]
pub struct ScriptStep {
    pub verb: &'static str,
    pub actor: Role,
    /// Mean place (cm) of the acting object when the action starts, relative to its place at
    /// the concept's start (the spot, for an inserted O1).
    pub start_offset: [f64; 2],
}

/// What the demonstrations of one concept agree on, and the script the robot will execute.
#[derive(Clone, Debug)]
pub struct ConceptModel {
    pub concept: Concept,
    pub demos: usize,
    /// The start relation of O2 seen from O1, each property (relDist, relOri) kept when
    /// equal in every demonstration.
    pub pre_dist: Option<u8>,
    pub pre_ori: Option<u8>,
    /// Each object's shape, when equal in every demonstration.
    pub pre_shape: [Option<Shape>; 2],
    /// Final relation of O2 seen from O1 → relative frequency, most frequent first (reported).
    pub post: Vec<((u8, u8), f64)>,
    /// The paper's postconditions: the final relDist of O2 seen from O1 → relative frequency,
    /// the final relOri → relative frequency (two ADs, as the paper writes them), and O2's
    /// discretised displacement (dispMag, dispOri; 0 when it did not move) → frequency.
    pub post_dist: Vec<(u8, f64)>,
    pub post_ori: Vec<(u8, f64)>,
    pub post_disp: Vec<((u8, u8), f64)>,
    /// Per demonstration: the displacement (cm) of O1 (from the spot when inserted) and O2.
    pub effects: Vec<[[f64; 2]; 2]>,
    /// The recognised basic actions with their acting object and start place.
    pub script: Vec<ScriptStep>,
    /// How far (cm) a perceived relation may be from a required one and still count
    /// ([`precondition_margin`]; 0 without perception noise).
    pub margin_cm: f64,
    pub recognised_steps: Vec<StepRecognition>,
}

/// An object's centre on the table (cm).
pub fn cm(o: &Object) -> Vector2<f64> {
    Vector2::new(f64::from(o.pos[0]) * 100.0, f64::from(o.pos[1]) * 100.0)
}

/// The insertion spot (cm).
pub fn spot() -> Vector2<f64> {
    Vector2::new(
        f64::from(INSERT_AT[0]) * 100.0,
        f64::from(INSERT_AT[1]) * 100.0,
    )
}

/// Relative frequencies of counted values, most frequent first (ties in value order).
fn frequencies<T: Ord + Copy>(counts: impl Iterator<Item = (T, usize)>, n: f64) -> Vec<(T, f64)> {
    let mut merged: Vec<(T, usize)> = Vec::new();
    for (v, c) in counts {
        match merged.iter_mut().find(|(k, _)| *k == v) {
            Some((_, total)) => *total += c,
            None => merged.push((v, c)),
        }
    }
    merged.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    merged.into_iter().map(|(v, c)| (v, c as f64 / n)).collect()
}

/// The value shared by all but at most `dissent` of `values` (the most frequent one, the
/// first on ties), if any.
fn agreed_but<T: PartialEq + Copy>(values: impl Iterator<Item = T>, dissent: usize) -> Option<T> {
    let values: Vec<T> = values.collect();
    let count = |v: T| values.iter().filter(|x| **x == v).count();
    let best = values.iter().copied().max_by_key(|v| count(*v))?;
    (values.len() - count(best) <= dissent).then_some(best)
}

/// How many demonstrations may disagree on a perceived relation that is still a
/// precondition: one in five. A centimetre of perception noise on both objects flips a
/// relation 2 cm from a cluster boundary in about one reading of ten, so with all N required
/// (the paper's words) most distance preconditions vanished (seed 1, a development seed:
/// moveAround, moveAway and inaRow lost theirs, and 147 concept sequences became valid).
pub fn relation_dissent(demos: usize) -> usize {
    demos / 5
}

fn agreed<T: PartialEq + Copy>(values: impl Iterator<Item = T>) -> Option<T> {
    let mut first = None;
    for v in values {
        match first {
            None => first = Some(v),
            Some(f) if f != v => return None,
            _ => {}
        }
    }
    first
}

/// χ²₂'s 99% quantile, 2 ln 100: a mean displacement beyond it is a move, not the camera.
const RESTING_QUANTILE: f64 = 9.210_340_371_976_184;

/// Whether N perceived displacements (cm) of one object show it moving at all. At rest, each
/// is the difference of two readings with σ per axis, so their mean is Gaussian with variance
/// 2σ²/N per axis and |mean|² / (2σ²/N) follows χ²₂. The object moved when that exceeds the
/// 99% quantile; without noise, whenever the mean is not zero.
pub fn moved_in_demonstrations(deltas: &[[f64; 2]], sigma_cm: f64) -> bool {
    if deltas.is_empty() {
        return false;
    }
    let n = deltas.len() as f64;
    let mean = deltas
        .iter()
        .fold([0.0, 0.0], |m, d| [m[0] + d[0] / n, m[1] + d[1] / n]);
    let squared = mean[0] * mean[0] + mean[1] * mean[1];
    squared > RESTING_QUANTILE * 2.0 * sigma_cm * sigma_cm / n
}

/// The one-sided 95% point of the standard normal.
const Z_95: f64 = 1.644_853_626_951_472_2;

/// How far (cm) a perceived offset between two objects may lie outside a required relation
/// and still count as it: the camera cannot tell them apart. Each object's centre has noise
/// σ per axis, so an offset has σ√2 per axis; a required relation is rejected only when the
/// offset is beyond the one-sided 5% point, 1.645 σ√2 (2.3 cm at σ = 1 cm). The level was
/// fixed before any run, not tuned. Without it, an initial offset 2° from a sector boundary
/// failed moveAway's precondition in about 4 readings of 10 (seed 3, development), and the
/// planner then inserted around the object it should have moved.
pub fn precondition_margin(sigma_cm: f64) -> f64 {
    Z_95 * std::f64::consts::SQRT_2 * sigma_cm.max(0.0)
}

/// Whether an offset `v` (cm) is within `margin` cm of distance cluster `dist` and of sector
/// `ori` (each when given): the planning program's `dist_within/4` and `sector_within/4`.
pub fn relation_within(v: Vector2<f64>, dist: Option<u8>, ori: Option<u8>, margin: f64) -> bool {
    dist.is_none_or(|d| dist_within(v, d, margin))
        && ori.is_none_or(|r| sector_within(v, r, margin))
}

/// Whether an offset `v` (cm) is within `margin` cm of distance cluster `d`
/// (`perception::rel_dist_cluster`'s bounds 6, 10, 14 cm).
fn dist_within(v: Vector2<f64>, d: u8, margin: f64) -> bool {
    let l = v.norm();
    let (lo, hi) = match d {
        1 => (f64::NEG_INFINITY, 6.0),
        2 => (6.0, 10.0),
        3 => (10.0, 14.0),
        _ => (14.0, f64::INFINITY),
    };
    l >= lo - margin && l < hi + margin
}

/// Whether an offset `v` (cm) is within `margin` cm of sector `r` (45° each, sector 1
/// centred on +x): inside it, or its perpendicular distance to the sector's nearer edge is at
/// most `margin`.
fn sector_within(v: Vector2<f64>, r: u8, margin: f64) -> bool {
    let t = v.y.atan2(v.x).to_degrees() - f64::from(r - 1) * 45.0 + 180.0;
    let gap = (t.rem_euclid(360.0) - 180.0).abs() - 22.5;
    gap <= 0.0 || (gap < 90.0 && v.norm() * gap.to_radians().sin() <= margin)
}

/// Where the robot saw object `name` (cm).
pub fn seen_at(p: &Percepts, name: &str) -> Vector2<f64> {
    p.objects
        .iter()
        .find(|o| o.name == name)
        .expect("both objects are on the table")
        .xy
}

pub(crate) fn fmt2(v: f64) -> String {
    format!("{:.2}", v + 0.0).replace("-0.00", "0.00")
}

impl ConceptModel {
    /// `sigma_cm` is the camera's noise: an object whose demonstrated displacements are
    /// what the camera shows of an object at rest ([`moved_in_demonstrations`]) did not move
    /// in any of them.
    pub fn from_demonstrations(d: &Demonstrations, r: &Recognition, sigma_cm: f64) -> ConceptModel {
        let [na, nb] = DEMO_NAMES;
        let start = |x: &Demo| relation(seen_at(&x.seen_start, na), seen_at(&x.seen_start, nb));
        let dissent = relation_dissent(d.demos.len());
        let pre_dist = agreed_but(d.demos.iter().map(|x| start(x).0), dissent);
        let pre_ori = agreed_but(d.demos.iter().map(|x| start(x).1), dissent);
        let shape = |s: &State, n: &str| {
            s.objects[s.index_of(n).expect("both objects are on the table")].shape
        };
        let pre_shape = [
            agreed(d.demos.iter().map(|x| shape(&x.start, na))),
            agreed(d.demos.iter().map(|x| shape(&x.start, nb))),
        ];
        let mut finals = Vec::new();
        let mut effects = Vec::new();
        for x in &d.demos {
            finals.push(relation(seen_at(&x.seen_end, na), seen_at(&x.seen_end, nb)));
            let delta = |n: &str| {
                let v = seen_at(&x.seen_end, n) - seen_at(&x.seen_start, n);
                [v.x, v.y]
            };
            effects.push([delta(na), delta(nb)]);
        }
        for role in 0..2 {
            let deltas: Vec<[f64; 2]> = effects.iter().map(|e| e[role]).collect();
            if !moved_in_demonstrations(&deltas, sigma_cm) {
                effects.iter_mut().for_each(|e| e[role] = [0.0, 0.0]);
            }
        }
        let n = d.demos.len().max(1) as f64;
        let post_dist = frequencies(finals.iter().map(|(dist, _)| (*dist, 1)), n);
        let post_ori = frequencies(finals.iter().map(|(_, ori)| (*ori, 1)), n);
        let post_disp = frequencies(
            effects.iter().map(|[_, o2]| {
                let disp = Displacement::of(Vector2::new(o2[0], o2[1]));
                ((disp.mag, disp.ori.unwrap_or(0)), 1)
            }),
            n,
        );
        let post = frequencies(finals.iter().map(|r| (*r, 1)), n);
        // The acting object's mean place before each recognised step (relative to its start).
        let mut script = Vec::new();
        for (t, s) in r.steps.iter().enumerate() {
            let Some(verb) = s.recognised else { continue };
            let name = DEMO_NAMES[s.actor];
            let mut offset = [0.0; 2];
            for x in &d.demos {
                if let Some(rec) = x.steps.get(t) {
                    let i = rec.index[s.actor];
                    let here = rec.before.objects[i].xy - seen_at(&x.seen_start, name);
                    offset[0] += here.x / n;
                    offset[1] += here.y / n;
                }
            }
            script.push(ScriptStep {
                verb,
                actor: s.actor,
                start_offset: offset,
            });
        }
        ConceptModel {
            concept: d.concept,
            demos: d.demos.len(),
            pre_dist,
            pre_ori,
            pre_shape,
            post,
            post_dist,
            post_ori,
            post_disp,
            effects,
            script,
            recognised_steps: r.steps.clone(),
            margin_cm: precondition_margin(sigma_cm),
        }
    }

    /// The (verb, acting object) pairs the robot executes.
    pub fn actions(&self) -> Vec<(&'static str, Role)> {
        self.script.iter().map(|s| (s.verb, s.actor)).collect()
    }

    /// Whether the preconditions hold for objects at `p1` (the spot, for an inserting concept)
    /// and `p2` (cm) with the given shapes.
    /// and `p2` (cm) with the given shapes. `seen`: the places are the camera's, so a relation
    /// within [`ConceptModel::margin_cm`] of the required one counts (the planning program's
    /// test); otherwise they are exact and the relation must be the required one.
    pub fn holds(
        &self,
        p1: Vector2<f64>,
        p2: Vector2<f64>,
        shapes: [Shape; 2],
        seen: bool,
    ) -> bool {
        let shapes_hold = (0..2).all(|i| self.pre_shape[i].is_none_or(|s| s == shapes[i]));
        if seen && self.margin_cm > 0.0 {
            let v = p2 - p1;
            return shapes_hold
                && self
                    .pre_dist
                    .is_none_or(|d| dist_within(v, d, self.margin_cm))
                && self
                    .pre_ori
                    .is_none_or(|r| sector_within(v, r, self.margin_cm));
        }
        let (d, r) = relation(p1, p2);
        self.pre_dist.is_none_or(|x| x == d) && self.pre_ori.is_none_or(|x| x == r) && shapes_hold
    }

    /// The concept's rules: preconditions, the postconditions of the setting, the penalty
    /// for executing it where its preconditions fail, and its effect on the objects outside it.
    pub fn rules(&self, setting: Setting) -> String {
        let c = self.concept.name();
        let when = format!("{c}(O1, O2, C2), C1 is C2 - 1, pre({c}, O1, O2, C1)");
        let mut out = String::new();
        self.write_header(&mut out);
        self.write_preconditions(&mut out);
        match setting {
            Setting::Metric => self.write_postconditions(&mut out, &when),
            Setting::Paper => paper::write_postconditions(self, &mut out, &when),
        }
        self.write_bystanders(setting, &mut out, &when);
        out
    }

    /// The comment lines: what the concept does and its recognised basic actions.
    fn write_header(&self, out: &mut String) {
        let c = self.concept.name();
        let _ = writeln!(out, "% {c}(O1, O2, C): {}.", self.concept.description());
        let script: Vec<String> = self
            .script
            .iter()
            .map(|s| format!("{}(O{})", s.verb, s.actor + 1))
            .collect();
        let _ = writeln!(
            out,
            "% Recognised basic actions: {}{}.",
            if self.concept.inserts() {
                "insert(O1), "
            } else {
                ""
            },
            script.join(", ")
        );
    }

    /// `pre/4` from the agreed properties, and the bookkeeping of a step that executes the
    /// concept: `acted/1`, `undefined/1` where the preconditions fail, `inserting/1`.
    fn write_preconditions(&self, out: &mut String) {
        let c = self.concept.name();
        let _ = writeln!(
            out,
            "% Preconditions: the properties equal in all {} demonstrations.",
            self.demos
        );
        let from = if self.concept.inserts() { "spot" } else { "O1" };
        let mut pre = vec![
            if self.concept.inserts() {
                "new(O1, C)".to_string()
            } else {
                "object(O1, C)".to_string()
            },
            "object(O2, C)".to_string(),
        ];
        if self.margin_cm > 0.0 && (self.pre_dist.is_some() || self.pre_ori.is_some()) {
            let m = fmt2(self.margin_cm);
            pre.push(format!("offset({from}, O2, X, Y, C)"));
            if let Some(d) = self.pre_dist {
                pre.push(format!("dist_within(X, Y, {d}, {m})"));
            }
            if let Some(r) = self.pre_ori {
                pre.push(format!("sector_within(X, Y, {r}, {m})"));
            }
        } else if self.pre_dist.is_some() || self.pre_ori.is_some() {
            // The cell is bound after the call, so that this call shares its table with the
            // rewards' (`final/4`) instead of enumerating the pairs of places once more.
            pre.push(format!("rel({from}, O2, PD, PR, C)"));
            if let Some(d) = self.pre_dist {
                pre.push(format!("PD = {d}"));
            }
            if let Some(r) = self.pre_ori {
                pre.push(format!("PR = {r}"));
            }
        }
        for (i, s) in self.pre_shape.iter().enumerate() {
            if let Some(s) = s {
                pre.push(format!("shape(O{}, {})", i + 1, s.name()));
            }
        }
        let _ = writeln!(out, "pre({c}, O1, O2, C) :- {}.", pre.join(", "));
        let _ = writeln!(out, "acted(C2) :- {c}(_, _, C2).");
        let _ = writeln!(
            out,
            "undefined(C2) :- {c}(O1, O2, C2), C1 is C2 - 1, \\+ pre({c}, O1, O2, C1)."
        );
        if self.concept.inserts() {
            let _ = writeln!(out, "inserting(C2) :- {c}(_, _, C2).");
        }
    }

    /// The demonstrated effects as one AD over `effect/5`, their displacements, and the new
    /// positions of O1 and O2 (`when`: the concept is executed where its preconditions hold).
    fn write_postconditions(&self, out: &mut String, when: &str) {
        let c = self.concept.name();
        let _ = writeln!(
            out,
            "% Postconditions: the {} demonstrated effects, equally likely (displacements in cm).",
            self.effects.len()
        );
        let p = tablog_core::ir::pretty::format_float(1.0 / self.effects.len().max(1) as f64);
        let heads: Vec<String> = (1..=self.effects.len())
            .map(|i| format!("{p}::effect({c}, {i}, O1, O2, C2)"))
            .collect();
        let _ = writeln!(out, "{} :-\n    {when}.", heads.join("; "));
        for (i, [d1, d2]) in self.effects.iter().enumerate() {
            let _ = writeln!(
                out,
                "displaced({c}, {}, {}, {}, {}, {}).",
                i + 1,
                fmt2(d1[0]),
                fmt2(d1[1]),
                fmt2(d2[0]),
                fmt2(d2[1])
            );
        }
        let o1_base = if self.concept.inserts() {
            "spot(BX, BY)"
        } else {
            "pos(O1, BX, BY, C1)"
        };
        let _ = writeln!(out, "pos(O1, X, Y, C2) :- effect({c}, I, O1, O2, C2), C1 is C2 - 1, {o1_base}, displaced({c}, I, DX, DY, _, _),\n    X is round(BX + DX), Y is round(BY + DY).");
        let _ = writeln!(out, "pos(O2, X, Y, C2) :- effect({c}, I, O1, O2, C2), C1 is C2 - 1, pos(O2, BX, BY, C1), displaced({c}, I, _, _, DX, DY),\n    X is round(BX + DX), Y is round(BY + DY).");
    }

    /// The objects outside the concept: a hit per basic action through the affordance model
    /// (metric: `hit/4` with `p_move/4`, shifted by `hs/6`; paper: `hit/6` with the model's
    /// `hit_effect/6`, shifted by `hd/6`), and their new positions after the hits' shifts.
    fn write_bystanders(&self, setting: Setting, out: &mut String, when: &str) {
        let c = self.concept.name();
        let (how, shift) = match setting {
            Setting::Metric => ("the affordance model", "hs"),
            Setting::Paper => ("the affordance model's effect distribution", "hd"),
        };
        let _ = writeln!(
            out,
            "% Objects outside the concept (notinC), hit through {how}."
        );
        let mut shifts = Vec::new();
        for (t, s) in self.script.iter().enumerate() {
            let t = t + 1;
            let _ = writeln!(out, "step_action({c}, {t}, {}).", s.verb);
            let base = match (s.actor, self.concept.inserts()) {
                (0, true) => "spot(BX, BY)",
                (0, false) => "pos(O1, BX, BY, C1)",
                _ => "pos(O2, BX, BY, C1)",
            };
            let (head, lookup) = match setting {
                Setting::Metric => (
                    format!("P::hit(X, {c}, {t}, C2)"),
                    format!("p_move({}, D, R, P)", s.verb),
                ),
                Setting::Paper => (
                    format!("P::hit(X, {c}, {t}, D, R, C2)"),
                    format!("hit_effect({}, D, R, P, _, _)", s.verb),
                ),
            };
            let _ = writeln!(
                out,
                "{head} :- {when}, notinC(X, O1, O2, C1), {base},\n    pos(X, PX, PY, C1), RX is PX - BX - {}, RY is PY - BY - {}, vec_rel(RX, RY, D, R), {lookup}.",
                fmt2(s.start_offset[0]),
                fmt2(s.start_offset[1]),
            );
            shifts.push(format!("{shift}(X, {c}, {t}, C2, DX{t}, DY{t})"));
        }
        let (sum_x, sum_y): (Vec<String>, Vec<String>) = (1..=self.script.len())
            .map(|t| (format!(" + DX{t}"), format!(" + DY{t}")))
            .unzip();
        let shift_goals = if shifts.is_empty() {
            String::new()
        } else {
            format!(", {}", shifts.join(", "))
        };
        let _ = writeln!(
            out,
            "pos(X, NX, NY, C2) :- {when}, notinC(X, O1, O2, C1), pos(X, PX, PY, C1){shift_goals},\n    NX is round(PX{}), NY is round(PY{}).",
            sum_x.concat(),
            sum_y.concat()
        );
    }
}

/// The shared rules, the interaction facts and every concept's rules: one program.
pub fn program(models: &[ConceptModel], interactions: &Interactions, setting: Setting) -> String {
    let mut p = String::from(GEOMETRY);
    let s = spot();
    let _ = writeln!(p, "spot({}, {}).", fmt2(s.x), fmt2(s.y));
    match setting {
        Setting::Metric => {
            p.push_str(METRIC_RULES);
            p.push_str(&interactions.facts());
        }
        Setting::Paper => {
            p.push_str(paper::RULES);
            p.push_str(&interactions.prototype_facts());
        }
    }
    for m in models {
        p.push('\n');
        p.push_str(&m.rules(setting));
    }
    p
}
