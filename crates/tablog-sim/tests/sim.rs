//! The physics and perception of the simulated tabletop (`tablog_sim`): determinism and each
//! action's qualitative effect, checked on discretised effects in clean scenes.

use tablog_sim::actions::{execute, Action, Noise, Outcome};
use tablog_sim::perception::{effects, Effects, SensorNoise};
use tablog_sim::rng::Rng;
use tablog_sim::{Object, Shape, State};

fn scene(objects: &[(&str, Shape, f32, f32)]) -> State {
    State {
        objects: objects
            .iter()
            .map(|&(n, s, x, y)| Object::resting(n, s, x / 100.0, y / 100.0, 0.0))
            .collect(),
    }
}

fn run(state: &State, action: &str) -> (tablog_sim::actions::Outcome, Effects) {
    let action: Action = action.parse().expect("test action parses");
    let outcome = execute(state, &action, &Noise::NONE, &mut Rng::new(0)).expect("action runs");
    let fx = effects(&outcome, &SensorNoise::NONE, &SensorNoise::NONE);
    (outcome, fx)
}

fn moved_cm(o: &tablog_sim::actions::Outcome, i: usize) -> (f32, f32) {
    (
        (o.after.objects[i].pos[0] - o.before.objects[i].pos[0]) * 100.0,
        (o.after.objects[i].pos[1] - o.before.objects[i].pos[1]) * 100.0,
    )
}

#[test]
fn push_moves_the_object_away() {
    for shape in Shape::ALL {
        let s = scene(&[("a", shape, 0.0, 0.0)]);
        let (o, fx) = run(&s, "push(a)");
        let (dx, dy) = moved_cm(&o, 0);
        eprintln!("push {shape}: dx {dx:.2} dy {dy:.2} steps {}", o.steps);
        assert!(dy >= 1.0, "{shape}: moved {dy} cm away");
        assert!(dx.abs() < 1.0, "{shape}: sideways {dx} cm");
        assert!(fx.disp[0].mag >= 2);
        assert_eq!(fx.disp[0].ori, Some(3), "away");
    }
}

#[test]
fn tap_moves_the_object_left() {
    for shape in Shape::ALL {
        let s = scene(&[("a", shape, 0.0, 0.0)]);
        let (o, fx) = run(&s, "tap(a)");
        let (dx, dy) = moved_cm(&o, 0);
        eprintln!("tap {shape}: dx {dx:.2} dy {dy:.2} steps {}", o.steps);
        assert!(dx <= -1.0, "{shape}: moved {dx} cm in x");
        assert_eq!(fx.disp[0].ori, Some(5), "left");
    }
}

#[test]
fn grasp_relocates_right_and_away_and_the_object_rests_upright() {
    for shape in Shape::ALL {
        let s = scene(&[("a", shape, 0.0, 0.0)]);
        let (o, fx) = run(&s, "grasp(a)");
        let (dx, dy) = moved_cm(&o, 0);
        eprintln!(
            "grasp {shape}: dx {dx:.2} dy {dy:.2} tilt {:.4} steps {}",
            o.after.objects[0].tilt(),
            o.steps
        );
        assert!(dx > 8.0 && dy > 8.0, "{shape}: moved ({dx}, {dy}) cm");
        assert_eq!(fx.disp[0].mag, 4);
        assert_eq!(fx.disp[0].ori, Some(2), "right-away");
        assert!(o.after.objects[0].tilt() < 5f32.to_radians(), "upright");
        assert!(
            (o.after.objects[0].pos[2] - shape.half_height()).abs() < 2e-3,
            "on the table"
        );
    }
}

#[test]
fn a_pushed_object_hits_a_second_one_and_moves_it() {
    let s = scene(&[
        ("a", Shape::Cube, 0.0, 0.0),
        ("b", Shape::Cylinder, 0.0, 7.5),
    ]);
    let (o, fx) = run(&s, "push(a)");
    let (_, dyb) = moved_cm(&o, 1);
    eprintln!("push a into b: b dy {dyb:.2}, contacts {:?}", fx.contacts);
    assert!(dyb > 0.5, "b moved {dyb} cm");
    assert!(fx.contact(0, 1), "contact perceived");
    assert!(fx.touching_before.is_empty());
    // Far apart: no contact.
    let far = scene(&[
        ("a", Shape::Cube, 0.0, 0.0),
        ("b", Shape::Cylinder, 20.0, 0.0),
    ]);
    let (_, fx) = run(&far, "push(a)");
    assert!(!fx.contact(0, 1));
    assert_eq!(fx.disp[1].mag, 1);
    assert_eq!(fx.disp[1].ori, None);
}

#[test]
fn tapped_object_hits_its_left_neighbour() {
    let s = scene(&[
        ("a", Shape::Cube, 0.0, 0.0),
        ("b", Shape::Cylinder, -7.0, 0.0),
    ]);
    let (o, fx) = run(&s, "tap(a)");
    let (dxb, _) = moved_cm(&o, 1);
    assert!(dxb < -1.0, "b moved {dxb} cm");
    assert!(fx.contact(0, 1));
    assert_eq!(fx.disp[1].ori, Some(5));
}

#[test]
fn outcomes_are_bit_identical() {
    let s = scene(&[
        ("a", Shape::Cube, 0.0, 0.0),
        ("b", Shape::Cylinder, -7.0, 0.0),
        ("c", Shape::Cube, 0.0, 11.0),
    ]);
    for (action, noise) in [("tap(a)", 0.0), ("push(a)", 1.0), ("grasp(b)", 1.0)] {
        let prints: Vec<u64> = (0..3)
            .map(|_| {
                let a: Action = action.parse().expect("parses");
                execute(&s, &a, &Noise::scaled(noise), &mut Rng::new(42))
                    .expect("runs")
                    .after
                    .fingerprint()
            })
            .collect();
        assert!(
            prints.windows(2).all(|w| w[0] == w[1]),
            "{action}: {prints:?}"
        );
    }
    // Noise changes the outcome, and a different seed gives a different one.
    let a: Action = "push(a)".parse().expect("parses");
    let one = execute(&s, &a, &Noise::scaled(1.0), &mut Rng::new(1))
        .expect("runs")
        .after
        .fingerprint();
    let two = execute(&s, &a, &Noise::scaled(1.0), &mut Rng::new(2))
        .expect("runs")
        .after
        .fingerprint();
    assert_ne!(one, two);
}

#[test]
fn grasp_preconditions_and_insert() {
    let s = scene(&[
        ("a", Shape::Cube, 0.0, 0.0),
        ("b", Shape::Cylinder, 0.0, 5.2),
    ]);
    let a: Action = "grasp(a)".parse().expect("parses");
    let err =
        execute(&s, &a, &Noise::NONE, &mut Rng::new(0)).expect_err("the cylinder is in the way");
    assert!(err.to_string().contains("in the way"), "{err}");
    let (o, fx) = run(&s, "insert(c, cylinder)");
    assert_eq!(o.after.objects.len(), 3);
    assert_eq!(o.after.objects[2].name, "c");
    assert!(fx.disp.iter().all(|d| d.mag == 1));
    let again: Action = "insert(c, cube)".parse().expect("parses");
    assert!(execute(&o.after, &again, &Noise::NONE, &mut Rng::new(0)).is_err());
    assert!("jump(a)".parse::<Action>().is_err());
    assert!("tap(a".parse::<Action>().is_err());
    assert!("insert(c, sphere)".parse::<Action>().is_err());
}

#[test]
fn the_svg_strip_is_well_formed_xml_with_one_frame_per_step() {
    use tablog_sim::render::{frames, svg};
    let start = scene(&[
        ("a", Shape::Cube, 0.0, 0.0),
        ("b", Shape::Cylinder, 0.0, 7.5),
        ("c&d", Shape::Cube, -15.0, 0.0),
    ]);
    let mut outcomes = Vec::new();
    let mut state = start.clone();
    for a in ["push(a)", "grasp(b)", "tap(a)"] {
        let (o, _) = run(&state, a);
        state = o.after.clone();
        outcomes.push(o);
    }
    let text = svg(&frames(&start, &outcomes));
    let doc = roxmltree::Document::parse(&text).expect("the SVG is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(str::to_string))
        .collect();
    for title in ["start", "1: push(a)", "2: grasp(b)", "3: tap(a)"] {
        assert!(texts.iter().any(|t| t == title), "missing title {title}");
    }
    assert!(
        texts.iter().any(|t| t == "c&d"),
        "labels are escaped and kept"
    );
    assert!(
        texts.iter().any(|t| t.starts_with("contact: a-b")),
        "{texts:?}"
    );
    // Every frame draws each object (cubes as rects, cylinders as circles), and a dashed
    // outline of its old place when it moved at least 1 cm.
    let b_moved = outcomes
        .iter()
        .filter(|o| effects(o, &SensorNoise::NONE, &SensorNoise::NONE).disp[1].mag > 1)
        .count();
    assert!(b_moved >= 2, "b is hit by a and then grasped");
    let circles = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("r") != Some("3"))
        .count();
    assert_eq!(circles, 4 + b_moved);
    let ghosts = doc
        .descendants()
        .filter(|n| n.attribute("stroke-dasharray") == Some("4 3"))
        .count();
    let moved: usize = outcomes
        .iter()
        .map(|o| {
            effects(o, &SensorNoise::NONE, &SensorNoise::NONE)
                .disp
                .iter()
                .filter(|d| d.mag > 1)
                .count()
        })
        .sum();
    assert_eq!(ghosts, moved + 1, "one per moved object, and the legend's");
    let paths: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .collect();
    assert_eq!(
        paths.len(),
        9,
        "one hand path per action, from above, from the side and in 3-D"
    );
    // An arrowhead takes the direction of its path's last segment: it must have one.
    for p in &paths {
        let points: Vec<&str> = p.attribute("points").expect("points").split(' ').collect();
        assert!(points.len() >= 2);
        assert_ne!(
            points[points.len() - 1],
            points[points.len() - 2],
            "a zero-length last segment"
        );
    }
    // SVG 1.1 markers only (SVG 2's context-stroke draws black in some renderers).
    assert!(!text.contains("context-stroke") && !text.contains("auto-start-reverse"));
    for label in [
        "10 cm",
        "side view (from the robot)",
        "3-D view (from the robot, the left and above)",
        "displacement",
        "hand path",
    ] {
        assert!(text.contains(label), "{label}");
    }
    let page = tablog_sim::render::html(&tablog_sim::render::frames(&start, &outcomes));
    assert_eq!(
        page.matches("<div class=\"frame").count(),
        outcomes.len() + 1,
        "one picture per frame"
    );
    // Ids are unique in a page: the arrowheads are defined once, outside the frames.
    assert_eq!(page.matches("id=\"arrow-hand\"").count(), 1);
    assert!(page.contains("setInterval") && page.starts_with("<!DOCTYPE html>"));
    // The 3-D view draws every object of every frame with its faces turned to the viewer: a
    // cube shows 3 of its 6, a standing cylinder its top and half of its 24 sides.
    let view3d: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some("view3d"))
        .collect();
    assert_eq!(view3d.len(), outcomes.len() + 1, "one 3-D view per frame");
    for (k, v) in view3d.iter().enumerate() {
        let bodies: Vec<_> = v
            .children()
            .filter(|n| n.has_tag_name("g") && n.children().any(|t| t.has_tag_name("title")))
            .collect();
        assert_eq!(bodies.len(), 3, "frame {k}: one body per object");
        for b in bodies {
            let faces = b.children().filter(|n| n.has_tag_name("polygon")).count();
            let name = b
                .children()
                .find(|t| t.has_tag_name("title"))
                .and_then(|t| t.text());
            let upright = |n: &str| state_at(&start, &outcomes, k, n).pos[2] > 0.02;
            match name {
                Some(n @ ("a" | "c&d")) => {
                    assert!(
                        (1..=3).contains(&faces),
                        "frame {k}: cube {n} shows {faces} faces"
                    );
                }
                Some("b") if upright("b") => assert_eq!(faces, 13, "frame {k}: cylinder b"),
                Some("b") => assert!(faces >= 2),
                other => panic!("unexpected body {other:?}"),
            }
        }
    }
    let arrows = doc
        .descendants()
        .filter(|n| n.has_tag_name("line") && n.attribute("stroke") == Some("#111"))
        .count();
    assert!(arrows >= 4, "displacement arrows: {arrows}");
}

/// The object named `name` in frame `k` (0: the start state).
fn state_at<'a>(start: &'a State, outcomes: &'a [Outcome], k: usize, name: &str) -> &'a Object {
    let state = if k == 0 {
        start
    } else {
        &outcomes[k - 1].after
    };
    state
        .objects
        .iter()
        .find(|o| o.name == name)
        .expect("the object")
}

#[test]
fn perception_noise_is_seeded_gaussian() {
    use tablog_sim::perception::percepts;
    let s = scene(&[
        ("a", Shape::Cube, 0.0, 0.0),
        ("b", Shape::Cylinder, 0.0, 9.0),
    ]);
    let exact = percepts(&s, Vec::new(), &SensorNoise::NONE);
    assert_eq!(
        exact.objects[1].xy.y, 9.0,
        "f32 metres read back as exact centimetres"
    );
    let read = |seed| {
        percepts(
            &s,
            Vec::new(),
            &SensorNoise {
                sigma_cm: 1.0,
                seed,
            },
        )
    };
    assert_eq!(read(3), read(3), "one seed, one reading");
    assert_ne!(read(3), read(4));
    // Over many readings the error has mean ~0 and standard deviation ~1 cm per axis.
    let errs: Vec<f64> = (0..2000)
        .map(|seed| read(seed).objects[0].xy.x - exact.objects[0].xy.x)
        .collect();
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let sd = (errs.iter().map(|e| (e - mean) * (e - mean)).sum::<f64>() / errs.len() as f64).sqrt();
    assert!(
        mean.abs() < 0.1 && (sd - 1.0).abs() < 0.1,
        "mean {mean}, sd {sd}"
    );
}
