//! The frames as an animation: one self-contained HTML page (no script or style from
//! elsewhere) that shows the frames' SVG pictures one after another, with play/pause, step
//! and a slider.

use super::{frame_svgs, Frame, MARKERS};
use std::fmt::Write;

/// The HTML page playing `frames` (about a second per frame; the last one stays).
pub fn html(frames: &[Frame]) -> String {
    let pictures = frame_svgs(frames);
    let mut out = String::from(concat!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n",
        "<title>tablog: the tabletop, step by step</title>\n",
        "<style>body{font-family:sans-serif;margin:16px} .frame{display:none} .frame.shown{display:block}",
        " #controls{margin:8px 0} button{font-size:15px;margin-right:6px} #step{margin-left:8px}</style>\n",
        "</head>\n<body>\n<div id=\"controls\">",
        "<button id=\"play\">pause</button><button id=\"back\">&#9664;</button><button id=\"next\">&#9654;</button>",
    ));
    let _ = writeln!(
        out,
        "<input id=\"slider\" type=\"range\" min=\"0\" max=\"{}\" value=\"0\"><span id=\"step\"></span></div>",
        pictures.len().saturating_sub(1)
    );
    // The arrowheads, once for every picture: a hidden frame's own copy would not be drawn.
    let _ = writeln!(
        out,
        "<svg width=\"0\" height=\"0\" style=\"position:absolute\" aria-hidden=\"true\">{MARKERS}</svg>"
    );
    for (k, svg) in pictures.iter().enumerate() {
        let shown = if k == 0 { " shown" } else { "" };
        let _ = writeln!(out, "<div class=\"frame{shown}\">\n{svg}</div>");
    }
    let _ = writeln!(
        out,
        "<script>\n{}</script>\n</body>\n</html>",
        PLAYER.replace("FRAMES", &pictures.len().to_string())
    );
    out
}

/// The player: a timer steps through the frames until the last, the buttons and the slider
/// move by hand (and pause).
const PLAYER: &str = r#"const frames = document.querySelectorAll('.frame');
const slider = document.getElementById('slider');
const step = document.getElementById('step');
const play = document.getElementById('play');
let current = 0, timer = null;
function show(k) {
  frames[current].classList.remove('shown');
  current = Math.max(0, Math.min(FRAMES - 1, k));
  frames[current].classList.add('shown');
  slider.value = current;
  step.textContent = 'frame ' + (current + 1) + ' of ' + FRAMES;
}
function stop() { clearInterval(timer); timer = null; play.textContent = 'play'; }
function start() {
  if (current === FRAMES - 1) show(0);
  play.textContent = 'pause';
  timer = setInterval(() => { if (current === FRAMES - 1) stop(); else show(current + 1); }, 1100);
}
play.onclick = () => timer ? stop() : start();
document.getElementById('back').onclick = () => { stop(); show(current - 1); };
document.getElementById('next').onclick = () => { stop(); show(current + 1); };
slider.oninput = () => { stop(); show(Number(slider.value)); };
show(0);
start();
"#;
