//! The tabletop commands end to end: `tablog sim` (report + SVG or HTML) and `tablog explore`
//! (CSV, then `tablog lfi` on it).

mod common;

use common::tablog;
use std::path::PathBuf;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tablog-tabletop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// `tablog sim` of the example scene with one push, drawn to `picture`.
fn push_and_render(picture: &std::path::Path) -> (i32, String, String) {
    let path = picture.to_str().expect("utf-8 path");
    tablog(&[
        "sim",
        "../../examples/scene.pl",
        "--do",
        "push(o1)",
        "--render",
        path,
    ])
}

#[test]
fn sim_pushes_and_renders_the_example_scene() {
    let svg = temp("out.svg");
    let (code, out, err) = push_and_render(&svg);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("step 1: push(o1)\n  o1: disp_mag 4, disp_ori 3 (away)"),
        "{out}"
    );
    assert!(out.contains("contact(o1,o2)"), "{out}");
    let text = std::fs::read_to_string(&svg).expect("the SVG was written");
    roxmltree::Document::parse(&text).expect("well-formed SVG");
    // The same steps as an animation: an HTML page with one picture per frame.
    let page = temp("out.html");
    let page_path = page.to_str().expect("utf-8 path");
    let (code, out, err) = tablog(&[
        "sim",
        "../../examples/scene.pl",
        "--do",
        "push(o1)",
        "--render",
        page_path,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("(2 frames)"), "{out}");
    let html = std::fs::read_to_string(&page).expect("the page was written");
    assert_eq!(html.matches("<div class=\"frame").count(), 2);
    assert_eq!(
        html.matches("id=\"arrow\"").count(),
        1,
        "arrowheads defined once"
    );
}

#[test]
fn sim_renders_a_png_image_of_the_strip_at_twice_its_size() {
    let svg = temp("twin.svg");
    let (code, _, err) = push_and_render(&svg);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).expect("the SVG was written");
    let doc = roxmltree::Document::parse(&text).expect("well-formed SVG");
    let size = |name: &str| -> u32 {
        doc.root_element()
            .attribute(name)
            .and_then(|v| v.parse().ok())
            .expect("a numeric size")
    };
    let png = temp("twin.png");
    let (code, out, err) = push_and_render(&png);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("(2 frames)"), "{out}");
    let bytes = std::fs::read(&png).expect("the PNG was written");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "a PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().expect("4 bytes"));
    assert_eq!((be(16), be(20)), (2 * size("width"), 2 * size("height")));
    // Not a blank image: the table, the objects and the labels make it compress poorly.
    assert!(bytes.len() > 20_000, "{} bytes", bytes.len());
    // Any other extension is refused before anything runs.
    let gif = temp("twin.gif");
    let (code, _, err) = push_and_render(&gif);
    assert_eq!(code, 1);
    assert!(err.contains("FILE.svg, FILE.png or FILE.html"), "{err}");
    assert!(!gif.exists());
}

#[test]
fn sim_reports_bad_actions_and_scenes() {
    let (code, _, err) = tablog(&["sim", "../../examples/scene.pl", "--do", "kick(o1)"]);
    assert_eq!(code, 1);
    assert!(err.contains("cannot parse action `kick(o1)`"), "{err}");
    let (code, _, err) = tablog(&["sim", "../../examples/scene.pl", "--do", "tap(o9)"]);
    assert_eq!(code, 1);
    assert!(err.contains("no object `o9`"), "{err}");
    let (code, _, err) = tablog(&["sim", "../../examples/alarm.pl"]);
    assert_eq!(code, 1);
    assert!(err.contains("no scene_object/4 facts"), "{err}");
}

#[test]
fn explore_writes_one_row_per_trial() {
    let csv = temp("data.csv");
    let path = csv.to_str().expect("utf-8 path");
    let (code, out, err) = tablog(&["explore", "--pairs", "12", "--seed", "3", "-o", path]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("wrote 12 trials"), "{out}");
    let text = std::fs::read_to_string(&csv).expect("the CSV was written");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 13);
    assert!(lines[0].starts_with("trial,\"shape(main,cube)\""));
    assert!(lines[1..].iter().all(|l| l.split(',').count() == 46));
    let (_, _, _) = tablog(&["explore", "--pairs", "12", "--seed", "3", "-o", path]);
    assert_eq!(
        std::fs::read_to_string(&csv).expect("rewritten"),
        text,
        "same seed, same CSV"
    );
    // The file feeds `tablog lfi` as it is: its columns are the affordance model's atoms.
    let model = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/affordance_model.pl"
    );
    let learned = temp("learned.pl");
    let learned_path = learned.to_str().expect("utf-8 path");
    let (code, out, err) = tablog(&["lfi", model, path, "-O", learned_path]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with('-'), "a log-likelihood first: {out}");
    let program = std::fs::read_to_string(&learned).expect("the learned program");
    let shapes = program
        .lines()
        .find(|l| l.contains("::shape(O,cube)"))
        .expect("the shapes");
    assert!(!shapes.contains("t(_)"), "learned: {shapes}");
}
