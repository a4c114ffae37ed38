//! The tabletop from Python: a model's scene facts and its actions → the replayed timeline,
//! its states and steps as Python dictionaries, and its SVG.
//!
//! A model whose program describes a scene (`library(tabletop)` with `scene_object/…` facts)
//! keeps a list of executed actions, as the REPL's `:do` does. Every inference run replays
//! them first ([`tablog::repl::actions_first`]), so queries see the world after them; this
//! module replays them once more, outside any run, to report and draw them.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use tablog_sim::perception::SECTOR_NAMES;
use tablog_tabletop::Timeline;

pub use tablog::tabletop_cli::{parse_action, replay};

/// State `i` as perceived: `{"objects": [(name, shape, x_cm, y_cm)], "relations":
/// [(a, b, rel_dist, rel_ori, sector name, touching)]}`.
pub fn state_to_py<'py>(
    py: Python<'py>,
    timeline: &mut Timeline,
    i: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let p = timeline.percepts(i).clone();
    let objects = PyList::empty(py);
    for o in &p.objects {
        objects.append((o.name.as_str(), o.shape.name(), o.xy.x, o.xy.y))?;
    }
    let relations = PyList::empty(py);
    let n = p.objects.len();
    for a in 0..n {
        for b in a + 1..n {
            let sector = p.rel_ori(a, b);
            relations.append((
                p.objects[a].name.as_str(),
                p.objects[b].name.as_str(),
                p.rel_dist(a, b),
                sector,
                SECTOR_NAMES[usize::from(sector - 1)],
                p.touches(a, b),
            ))?;
        }
    }
    let out = PyDict::new(py);
    out.set_item("objects", objects)?;
    out.set_item("relations", relations)?;
    Ok(out)
}

/// Step `k` (from 1): `{"action", "displacements": [(object, disp_mag, disp_ori or None,
/// dx_cm, dy_cm)], "contacts": [(a, b)], "toppled": [object]}`.
pub fn step_to_py<'py>(
    py: Python<'py>,
    timeline: &Timeline,
    actions: &[String],
    k: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let step = &timeline.steps[k - 1];
    let objects = &step.outcome.after.objects;
    let moved = PyList::empty(py);
    for (o, d) in objects.iter().zip(&step.effects.disp) {
        moved.append((o.name.as_str(), d.mag, d.ori, d.delta.x, d.delta.y))?;
    }
    let contacts = PyList::empty(py);
    for &(a, b) in &step.effects.contacts {
        contacts.append(PyTuple::new(
            py,
            [objects[a].name.as_str(), objects[b].name.as_str()],
        )?)?;
    }
    let toppled: Vec<&str> = step
        .effects
        .toppled
        .iter()
        .map(|&t| objects[t].name.as_str())
        .collect();
    let out = PyDict::new(py);
    out.set_item("action", actions[k - 1].as_str())?;
    out.set_item("displacements", moved)?;
    out.set_item("contacts", contacts)?;
    out.set_item("toppled", toppled)?;
    Ok(out)
}

/// The scene and every step, one frame each, as SVG (the CLI's `--render`).
pub fn svg(timeline: &Timeline, last_only: bool) -> String {
    tablog::tabletop_cli::timeline_svg(timeline, last_only)
}
