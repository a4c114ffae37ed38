//! Stage 3: demonstrations + recognised scripts → concept models, and their ProbLog text.
//!
//! A [`ConceptModel`] holds what the demonstrations agree on. Preconditions: the properties of
//! the concept's start state that are equal in all N demonstrations (the relation of O2 seen
//! from O1, where O1 stands at the insertion `spot` for an inserting concept, and each
//! object's shape). Postconditions: the distribution of the final relation of O2 seen from O1
//! over the demonstrations, and each object's mean displacement (for the objects outside the
//! concept). [`ConceptModel::rules`] writes them in the paper's rule form with a concept
//! sequence number C (`rel(O1, O2, D, R, C)`: O2 seen from O1 at distance cluster D and
//! orientation sector R after C concepts):
//!
//! ```text
//! 0.8::rel(O1,O2,1,3,C2); 0.2::rel(O1,O2,2,3,C2) :- nextTo(O1,O2,C2), C1 is C2-1, pre(nextTo,O1,O2,C1).
//! undefined(C2) :- nextTo(O1,O2,C2), C1 is C2-1, \+ pre(nextTo,O1,O2,C1).
//! ```
//!
//! Objects outside the concept (`notinC`) keep their relations among themselves; the relation
//! of a moved object to them is predicted through the concept's other object when that one
//! stays put (the two relations' representative vectors are added, [`GEOMETRY`]), or by
//! shifting the old relation by the object's mean displacement when both move.

use super::concepts::Recognition;
use super::concepts::StepRecognition;
use super::concepts::{relation, Concept, Demonstrations, Role};
use crate::sim::Shape;
use nalgebra::Vector2;
use std::fmt::Write;

/// Shared rules: representative vectors of the relation clusters (cm) and their algebra.
pub const GEOMETRY: &str = "\
% Geometry of the relations (cm). A relation (D, R) stands for the vector of length rep_dist(D)
% in the middle of sector R; vec_rel/4 discretises a vector back (the perception's clusters).
rep_dist(1, 5.5). rep_dist(2, 8.0). rep_dist(3, 12.0). rep_dist(4, 17.0).
rel_vec(D, R, X, Y) :- rep_dist(D, L), A is (R - 1) * pi / 4, X is L * cos(A), Y is L * sin(A).
dist_cluster(L, 1) :- L < 6.
dist_cluster(L, 2) :- L >= 6, L < 10.
dist_cluster(L, 3) :- L >= 10, L < 14.
dist_cluster(L, 4) :- L >= 14.
vec_rel(X, Y, D, R) :- L is sqrt(X * X + Y * Y), dist_cluster(L, D),
    T is atan2(Y, X) * 180 / pi + 382.5, R is 1 + floor(T - 360 * floor(T / 360)) // 45.
compose(D1, R1, D2, R2, D, R) :- rel_vec(D1, R1, X1, Y1), rel_vec(D2, R2, X2, Y2),
    X is X1 + X2, Y is Y1 + Y2, vec_rel(X, Y, D, R).
shifted(D1, R1, SX, SY, D, R) :- rel_vec(D1, R1, X1, Y1), X is X1 - SX, Y is Y1 - SY, vec_rel(X, Y, D, R).
opposite(R, S) :- S is (R + 3) mod 8 + 1.
% Relations in both directions; objects outside a concept.
sees(A, B, D, R, C) :- rel(A, B, D, R, C).
sees(A, B, D, R, C) :- rel(B, A, D, R0, C), opposite(R0, R).
notinC(X, O1, O2, C) :- object(X, C), X \\== O1, X \\== O2.
% Frame: relations between objects that no concept of step C2 moves stay as they were.
rel(A, B, D, R, C2) :- step(C2), C1 is C2 - 1, rel(A, B, D, R, C1), \\+ moves(A, C2), \\+ moves(B, C2).
object(X, C2) :- step(C2), C1 is C2 - 1, object(X, C1).
% Objects brought in: new(O, C) when O is the next one after C concepts; the run ends with
% the concept that brings in the last one.
brought(C2, K) :- step(C2), C1 is C2 - 1, brought(C1, K0), inserting(C2), K is K0 + 1.
brought(C2, K) :- step(C2), C1 is C2 - 1, brought(C1, K), \\+ inserting(C2).
new(O, C) :- new_object(O, K), brought(C, B), K =:= B + 1.
ended(C) :- brought(C, K), new_objects(N), K >= N.
live(C2) :- step(C2), C1 is C2 - 1, \\+ ended(C1).
";

/// What the demonstrations of one concept agree on, and the script the robot will execute.
#[derive(Clone, Debug)]
pub struct ConceptModel {
    pub concept: Concept,
    pub demos: usize,
    /// The start relation (relDist, relOri) of O2 seen from O1, when equal in every demo.
    pub pre_relation: Option<(u8, u8)>,
    /// Each object's shape, when equal in every demonstration.
    pub pre_shape: [Option<Shape>; 2],
    /// Final relation of O2 seen from O1 → relative frequency, most frequent first.
    pub post: Vec<((u8, u8), f64)>,
    /// Mean displacement (cm) of O1 and O2 over the concept (O1's from the insertion spot).
    pub shift: [[f64; 2]; 2],
    /// The recognised basic actions (verb, acting object).
    pub script: Vec<(&'static str, Role)>,
    pub recognised_steps: Vec<StepRecognition>,
}

fn cm(o: &crate::sim::Object) -> Vector2<f64> {
    Vector2::new(f64::from(o.pos[0]) * 100.0, f64::from(o.pos[1]) * 100.0)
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

impl ConceptModel {
    pub fn from_demonstrations(d: &Demonstrations, r: &Recognition) -> ConceptModel {
        let [na, nb] = super::concepts::DEMO_NAMES;
        let pos = |s: &crate::sim::State, n: &str| {
            cm(&s.objects[s.index_of(n).expect("both objects are on the table")])
        };
        let pre_relation = agreed(
            d.demos
                .iter()
                .map(|x| relation(pos(&x.start, na), pos(&x.start, nb))),
        );
        let shape = |s: &crate::sim::State, n: &str| {
            s.objects[s.index_of(n).expect("both objects are on the table")].shape
        };
        let pre_shape = [
            agreed(d.demos.iter().map(|x| shape(&x.start, na))),
            agreed(d.demos.iter().map(|x| shape(&x.start, nb))),
        ];
        let mut counts: Vec<((u8, u8), usize)> = Vec::new();
        let mut shift = [[0.0; 2]; 2];
        for x in &d.demos {
            let rel = relation(pos(&x.end, na), pos(&x.end, nb));
            match counts.iter_mut().find(|(k, _)| *k == rel) {
                Some((_, c)) => *c += 1,
                None => counts.push((rel, 1)),
            }
            for (role, name) in [na, nb].iter().enumerate() {
                let delta = pos(&x.end, name) - pos(&x.start, name);
                shift[role][0] += delta.x / d.demos.len() as f64;
                shift[role][1] += delta.y / d.demos.len() as f64;
            }
        }
        counts.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let n = d.demos.len().max(1) as f64;
        let post = counts.into_iter().map(|(k, c)| (k, c as f64 / n)).collect();
        ConceptModel {
            concept: d.concept,
            demos: d.demos.len(),
            pre_relation,
            pre_shape,
            post,
            shift,
            script: r.script(),
            recognised_steps: r.steps.clone(),
        }
    }

    /// Whether role `role` moves during the concept (an inserted O1 always does).
    pub fn moves(&self, role: Role) -> bool {
        (role == 0 && self.concept.inserts())
            || Vector2::new(self.shift[role][0], self.shift[role][1]).norm() > 1.0
    }

    /// Whether the preconditions hold for objects at `p1` (the spot, for an inserting concept)
    /// and `p2` (cm) with the given shapes.
    pub fn holds(&self, p1: Vector2<f64>, p2: Vector2<f64>, shapes: [Shape; 2]) -> bool {
        self.pre_relation.is_none_or(|r| relation(p1, p2) == r)
            && (0..2).all(|i| self.pre_shape[i].is_none_or(|s| s == shapes[i]))
    }

    /// The concept's rules (preconditions, postconditions, objects outside it, the penalty
    /// for executing it where its preconditions fail).
    pub fn rules(&self) -> String {
        let c = self.concept.name();
        let mut out = String::new();
        let _ = writeln!(out, "% {c}(O1, O2, C): {}.", self.concept.description());
        let script: Vec<String> = self
            .script
            .iter()
            .map(|(v, r)| format!("{v}(O{})", r + 1))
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
        let _ = writeln!(
            out,
            "% Preconditions: the properties equal in all {} demonstrations.",
            self.demos
        );
        let from = if self.concept.inserts() { "spot" } else { "O1" };
        let mut pre = Vec::new();
        if self.concept.inserts() {
            pre.push("new(O1, C)".to_string());
        } else {
            pre.push("object(O1, C)".to_string());
        }
        pre.push("object(O2, C)".to_string());
        if let Some((d, r)) = self.pre_relation {
            pre.push(format!("rel({from}, O2, {d}, {r}, C)"));
        }
        for (i, s) in self.pre_shape.iter().enumerate() {
            if let Some(s) = s {
                pre.push(format!("shape(O{}, {})", i + 1, s.name()));
            }
        }
        let _ = writeln!(out, "pre({c}, O1, O2, C) :- {}.", pre.join(", "));
        let when = format!("{c}(O1, O2, C2), C1 is C2 - 1, pre({c}, O1, O2, C1)");
        let heads: Vec<String> = self
            .post
            .iter()
            .map(|((d, r), p)| {
                format!(
                    "{}::rel(O1, O2, {d}, {r}, C2)",
                    crate::ir::pretty::format_float(*p)
                )
            })
            .collect();
        let _ = writeln!(
            out,
            "% Postconditions: the final relations over the demonstrations."
        );
        let _ = writeln!(out, "{} :-\n    {when}.", heads.join("; "));
        let _ = writeln!(
            out,
            "undefined(C2) :- {c}(O1, O2, C2), C1 is C2 - 1, \\+ pre({c}, O1, O2, C1)."
        );
        if self.concept.inserts() {
            let _ = writeln!(out, "object(O1, C2) :- {c}(O1, O2, C2).");
            let _ = writeln!(out, "inserting(C2) :- {c}(_, _, C2).");
        }
        for role in 0..2 {
            if self.moves(role) {
                let _ = writeln!(out, "moves(O{}, C2) :- {c}(O1, O2, C2).", role + 1);
            }
        }
        let _ = writeln!(out, "% Objects outside the concept (notinC).");
        for role in 0..2usize {
            if !self.moves(role) {
                continue;
            }
            let (me, other) = (format!("O{}", role + 1), format!("O{}", 2 - role));
            if !self.moves(1 - role) {
                let _ = writeln!(
                    out,
                    "rel({me}, X, D, R, C2) :- {when}, notinC(X, O1, O2, C1),\n    sees({me}, {other}, D1, R1, C2), rel({other}, X, D2, R2, C1), compose(D1, R1, D2, R2, D, R)."
                );
                let _ = writeln!(
                    out,
                    "rel(spot, {me}, D, R, C2) :- {when},\n    rel(spot, {other}, D1, R1, C1), sees({other}, {me}, D2, R2, C2), compose(D1, R1, D2, R2, D, R)."
                );
            } else {
                let [sx, sy] = self.shift[role];
                let _ = writeln!(out, "rel({me}, X, D, R, C2) :- {when}, notinC(X, O1, O2, C1),\n    rel({me}, X, D1, R1, C1), shifted(D1, R1, {sx:.1}, {sy:.1}, D, R).");
            }
        }
        out
    }
}
