//! The paper setting's concept rules: a [`ConceptModel`] → its relational postconditions as
//! ProbLog text, and the shared rules that move its bystanders by the affordance model's
//! expected effect (the bystanders' hits are written with the metric ones, in
//! [`ConceptModel::rules`]).
//!
//! Postconditions are what the paper writes: one AD over the final relDist of O2 seen from O1,
//! one over the final relOri, and one over O2's discretised displacement (dispMag, dispOri),
//! each with the demonstrations' relative frequencies:
//!
//! ```text
//! 0.8::post_dist(nextTo, 1, O1, O2, C2); 0.2::post_dist(nextTo, 2, O1, O2, C2) :- nextTo(O1, O2, C2), ...
//! ```
//!
//! A relation says nothing about the objects the concept did not name, so to read O1's
//! relation to a third object the state keeps every object's place: O2 moves by the prototype
//! of its displacement cell, O1 stands where the prototype of its relation cell puts it from
//! O2 (prototypes: the mean offset of that cell over the robot's exploration, identical for
//! every concept). A bystander X of basic action t is hit with the learned model's
//! P(dispMag(sec) >= 3 | A_t, relDist, relOri) for its relation to the acting object, and moves
//! by the model's expected displacement of a moved secondary object,
//! Σ P(M | A_t, relDist, relOri) P(S | A_t, moved) · prototype(M, S) / P(moved). (One AD over
//! every (M, S) outcome, tried first, made a one-concept lookahead take over a minute.)

use super::ConceptModel;
use std::fmt::Write;

/// Shared rules of the paper setting.
pub const RULES: &str = "\
% A displacement cell's place: no move for dispMag 1, else the cell's prototype.
disp_shift(1, 0, 0.0, 0.0).
disp_shift(M, S, DX, DY) :- disp_proto(M, S, DX, DY).
% A bystander hit at basic action T (in relation D, R to the acting object) moves by the
% model's expected displacement of a secondary object that moved (0 if not hit).
hit_any(X, Concept, T, C2) :- hit(X, Concept, T, _, _, C2).
hd(X, Concept, T, C2, DX, DY) :- hit(X, Concept, T, D, R, C2), step_action(Concept, T, A), hit_effect(A, D, R, _, DX, DY).
hd(X, Concept, T, C2, 0.0, 0.0) :- \\+ hit_any(X, Concept, T, C2).
";

/// One AD with the given heads `(value, probability)` of `post_<what>(c, value, O1, O2, C2)`.
fn ad<T: std::fmt::Display>(c: &str, what: &str, heads: &[(T, f64)], when: &str) -> String {
    let heads: Vec<String> = heads
        .iter()
        .map(|(v, p)| {
            format!(
                "{}::post_{what}({c}, {v}, O1, O2, C2)",
                tablog_core::ir::pretty::format_float(*p)
            )
        })
        .collect();
    format!("{} :-\n    {when}.\n", heads.join("; "))
}

/// The relational postconditions and the places of O1 and O2 they imply.
pub fn write_postconditions(m: &ConceptModel, out: &mut String, when: &str) {
    let c = m.concept.name();
    let _ = writeln!(
        out,
        "% Postconditions: over the {} demonstrations, the final relDist and relOri of O2 seen from O1,\n% and O2's discretised displacement (dispMag, dispOri; 0 = did not move).",
        m.demos
    );
    out.push_str(&ad(c, "dist", &m.post_dist, when));
    out.push_str(&ad(c, "ori", &m.post_ori, when));
    let disp: Vec<(String, f64)> = m
        .post_disp
        .iter()
        .map(|((mag, ori), p)| (format!("{mag}, {ori}"), *p))
        .collect();
    out.push_str(&ad(c, "disp", &disp, when));
    let _ = writeln!(out, "pos(O2, X, Y, C2) :- post_disp({c}, M, S, O1, O2, C2), C1 is C2 - 1, pos(O2, BX, BY, C1), disp_shift(M, S, DX, DY),\n    X is round(BX + DX), Y is round(BY + DY).");
    // O2's new place is computed again here rather than read at step C2: reading pos/4 at C2
    // would make O1's place depend on O2's and, through the concept with the roles swapped,
    // O2's on O1's, a cycle that grounds without end.
    let _ = writeln!(out, "pos(O1, X, Y, C2) :- post_dist({c}, D, O1, O2, C2), post_ori({c}, R, O1, O2, C2), post_disp({c}, M, S, O1, O2, C2),\n    C1 is C2 - 1, pos(O2, BX, BY, C1), disp_shift(M, S, SX, SY), rel_proto(D, R, DX, DY),\n    X is round(BX + SX - DX), Y is round(BY + SY - DY).");
}
