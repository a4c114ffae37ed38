//! The exploration recorder ("motor babbling"): seed × count → random two-object trials →
//! discretised rows, and [`csv`] to write them.
//!
//! Trial `i` draws everything from its own stream `derive(seed, EXPLORE, i)`, so a trial does
//! not depend on the others (and the output is the same however it is computed): the main
//! object's shape and place (within ±5 cm of the origin), the secondary's shape, distance
//! (5.5–17 cm, redrawn while the two would overlap) and direction (uniform), both turned by a
//! random yaw of at most ±10°, a uniformly drawn action on the main object (tap, push, grasp),
//! and the action noise (when enabled). A trial whose action's preconditions fail (a grasp
//! whose hand would hit the neighbour) is redrawn from the same stream.
//!
//! CSV format (documented in README.md): one header row, then one row per trial. Columns are
//! `trial`, then ground atoms over the roles `main` and `sec` with 1/0 values, named as the
//! affordance model (`examples/affordance_model.pl`) names them so that `tablog lfi` learns
//! from the file as it is, and quoted as CSV requires because they contain commas:
//! `"shape(main,cube)"`, …, `"initRelDist(main,sec,1..4)"`, `"initRelOri(main,sec,1..8)"` (the
//! direction of sec seen from main), `"touching(main,sec)"` (before the action),
//! `"handMotion(main,sec,tap|push|grasp)"`, `"dispMag(main|sec,1..4)"`,
//! `"dispOri(main|sec,1..8)"` (all 0 when dispMag is 1), `"contact(main,sec)"` (during the
//! action). Exactly one column of each categorical group is 1.

use super::actions::{execute, Action, Noise};
use super::perception::{effects, percepts, Effects, Percepts, SensorNoise};
use super::rng::{derive, Rng};
use super::{Object, Shape, SimError, State};

/// Stream tag of exploration trials.
const EXPLORE: u64 = 0xe4;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    pub seed: u64,
    pub trials: usize,
    /// Scale of the action noise (1.0 = the default robot noise, 0 = none).
    pub action_noise: f32,
    /// Perception noise σ in cm.
    pub sensor_sigma_cm: f64,
}

/// One recorded trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    pub index: usize,
    pub action: Action,
    pub before: Percepts,
    pub effects: Effects,
}

const VERBS: [&str; 3] = ["tap", "push", "grasp"];

fn draw_scene(rng: &mut Rng) -> State {
    let shape = |r: &mut Rng| Shape::ALL[r.below(2)];
    let yaw = |r: &mut Rng| r.uniform(-10.0, 10.0).to_radians() as f32;
    let (sm, ss) = (shape(rng), shape(rng));
    let (mx, my) = (rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
    let (ym, ys) = (yaw(rng), yaw(rng));
    loop {
        let d = rng.uniform(0.055, 0.17);
        let theta = rng.uniform(0.0, std::f64::consts::TAU);
        let main = Object::resting("main", sm, mx as f32, my as f32, ym);
        let sec = Object::resting(
            "sec",
            ss,
            (mx + d * theta.cos()) as f32,
            (my + d * theta.sin()) as f32,
            ys,
        );
        if !overlap(&main, &sec) {
            return State {
                objects: vec![main, sec],
            };
        }
    }
}

/// Conservative overlap test on the footprints' bounding circles, with 2 mm clearance.
fn overlap(a: &Object, b: &Object) -> bool {
    let r = |o: &Object| match o.shape {
        Shape::Cube => 0.025 * std::f32::consts::SQRT_2,
        Shape::Cylinder => 0.025,
    };
    let d = ((a.pos[0] - b.pos[0]).powi(2) + (a.pos[1] - b.pos[1]).powi(2)).sqrt();
    d < r(a) + r(b) + 0.002
}

/// Runs trial `index`.
pub fn trial(options: &Options, index: usize) -> Result<Trial, SimError> {
    let mut rng = Rng::new(derive(options.seed, EXPLORE, index as u64));
    let noise = Noise::scaled(options.action_noise);
    for _attempt in 0..100 {
        let state = draw_scene(&mut rng);
        let verb = VERBS[rng.below(VERBS.len())];
        let action: Action = format!("{verb}(main)").parse()?;
        let sensor = SensorNoise {
            sigma_cm: options.sensor_sigma_cm,
            seed: rng.next_u64(),
        };
        let sensor_after = SensorNoise {
            seed: rng.next_u64(),
            ..sensor
        };
        match execute(&state, &action, &noise, &mut rng) {
            Ok(outcome) => {
                let before = percepts(&state, outcome.touching_before.clone(), &sensor);
                let effects = effects(&outcome, &sensor, &sensor_after);
                return Ok(Trial {
                    index,
                    action,
                    before,
                    effects,
                });
            }
            Err(SimError::ActionFailed { .. }) => continue,
            Err(e) => return Err(e),
        }
    }
    Err(SimError::ActionFailed {
        action: format!("trial {index}"),
        reason: "no executable action in 100 draws".into(),
    })
}

/// Runs `options.trials` trials over all cores (rayon). Trial `i` draws only from its own
/// stream, and the trials are collected in order, so the result is the serial run's.
pub fn run(options: &Options) -> Result<Vec<Trial>, SimError> {
    run_watched(options, &|| {})
}

/// [`run`], calling `on_trial` as each trial ends (from any thread: a progress bar).
pub fn run_watched(
    options: &Options,
    on_trial: &(dyn Fn() + Sync),
) -> Result<Vec<Trial>, SimError> {
    use rayon::prelude::*;
    (0..options.trials)
        .into_par_iter()
        .map(|i| {
            let t = trial(options, i);
            on_trial();
            t
        })
        .collect()
}

fn header() -> Vec<String> {
    let mut h = vec!["trial".to_string()];
    for role in ["main", "sec"] {
        h.extend(Shape::ALL.iter().map(|s| format!("shape({role},{s})")));
    }
    h.extend((1..=4).map(|k| format!("initRelDist(main,sec,{k})")));
    h.extend((1..=8).map(|k| format!("initRelOri(main,sec,{k})")));
    h.push("touching(main,sec)".into());
    h.extend(VERBS.iter().map(|v| format!("handMotion(main,sec,{v})")));
    for role in ["main", "sec"] {
        h.extend((1..=4).map(|k| format!("dispMag({role},{k})")));
    }
    for role in ["main", "sec"] {
        h.extend((1..=8).map(|k| format!("dispOri({role},{k})")));
    }
    h.push("contact(main,sec)".into());
    h
}

fn row(t: &Trial) -> Vec<String> {
    let b = |x: bool| if x { "1".to_string() } else { "0".to_string() };
    let mut r = vec![t.index.to_string()];
    for i in 0..2 {
        r.extend(
            Shape::ALL
                .iter()
                .map(|&s| b(t.before.objects[i].shape == s)),
        );
    }
    let (dist, ori) = (t.before.rel_dist(0, 1), t.before.rel_ori(0, 1));
    r.extend((1..=4).map(|k| b(dist == k)));
    r.extend((1..=8).map(|k| b(ori == k)));
    r.push(b(t.before.touches(0, 1)));
    r.extend(VERBS.iter().map(|v| b(t.action.verb() == *v)));
    for i in 0..2 {
        r.extend((1..=4).map(|k| b(t.effects.disp[i].mag == k)));
    }
    for i in 0..2 {
        r.extend((1..=8).map(|k| b(t.effects.disp[i].ori == Some(k))));
    }
    r.push(b(t.effects.contact(0, 1)));
    r
}

/// Quotes a CSV field when it holds a comma or a quote (RFC 4180).
fn field(s: &str) -> String {
    if s.contains([',', '"']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The CSV text of the trials (format in the module docs).
pub fn csv(trials: &[Trial]) -> String {
    let mut out = String::new();
    let line =
        |cells: Vec<String>| cells.iter().map(|c| field(c)).collect::<Vec<_>>().join(",") + "\n";
    out.push_str(&line(header()));
    for t in trials {
        out.push_str(&line(row(t)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{csv, header, run, Options};

    #[test]
    fn rows_are_one_hot_and_reproducible() {
        let o = Options {
            seed: 5,
            trials: 6,
            action_noise: 1.0,
            sensor_sigma_cm: 0.0,
        };
        let trials = run(&o).expect("trials run");
        let text = csv(&trials);
        assert_eq!(
            text,
            csv(&run(&o).expect("trials run")),
            "same seed, same data"
        );
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 7);
        assert!(
            lines[0].starts_with("trial,\"shape(main,cube)\",\"shape(main,cylinder)\""),
            "{}",
            lines[0]
        );
        let width = header().len();
        assert_eq!(width, 46);
        assert!(
            lines[0].contains(
                ",\"handMotion(main,sec,tap)\",\"handMotion(main,sec,push)\",\"handMotion(main,sec,grasp)\","
            ),
            "{}",
            lines[0]
        );
        // Quoted headers hold commas: split the rows only.
        for l in &lines[1..] {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), width, "{l}");
            // shape(main) and shape(sec) are one-hot, as are initRelDist and handMotion.
            assert_eq!(cells[1..3].iter().filter(|c| **c == "1").count(), 1);
            assert_eq!(cells[3..5].iter().filter(|c| **c == "1").count(), 1);
            assert_eq!(cells[5..9].iter().filter(|c| **c == "1").count(), 1);
            assert_eq!(cells[18..21].iter().filter(|c| **c == "1").count(), 1);
        }
        assert_ne!(
            text,
            csv(&run(&Options { seed: 6, ..o }).expect("trials run"))
        );
    }
}
