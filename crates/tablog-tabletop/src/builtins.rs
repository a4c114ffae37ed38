//! The `library(tabletop)` builtins: heap terms ↔ the [`Timeline`] (see the crate docs for
//! when actions happen).
//!
//! Perception (the state perception reads now; deterministic, probability 1; they enumerate
//! when arguments are unbound and check when bound):
//! `tt_object(O)`, `tt_shape(O, cube|cylinder)`, `tt_pos(O, X, Y)` (cm, to 0.01),
//! `tt_rel_dist(A, B, 1..4)`, `tt_rel_ori(A, B, 1..8)` (B's direction seen from A),
//! `tt_contact(A, B)` (touching now). Effects of the last action (fail before any):
//! `tt_disp_mag(O, 1..4)`, `tt_disp_ori(O, 1..8)` (only for objects that moved ≥ 1 cm),
//! `tt_touched(A, B)` (A and B were in contact during it), `tt_last_action(A)`; and
//! `tt_step(N)`, the number of actions so far. Acting: `tt_act(A)` and
//! `tt_imagine(A, Effects)` with `Effects` a list of `disp_mag(O, M)`, `disp_ori(O, S)` and
//! `contact(A, B)` terms. An action is `tap(O)`, `push(O)`, `grasp(O)` or
//! `insert(O, cube|cylinder)`.

use crate::{scene, CallSite, Timeline};
use tablog_core::diagnostics::ErrorClass;
use tablog_core::ground::builtins::Table;
use tablog_core::ground::engine::{Cont, Engine, Halt, Res};
use tablog_core::ground::heap::TermRef;
use tablog_core::ir::symbol::Sym;
use tablog_core::ir::term::Cell;
use tablog_sim::actions::Action;
use tablog_sim::SimError;

/// The primitives, registered through [`crate::extension`].
pub const TABLE: Table = &[
    ("tt_object", 1, object),
    ("tt_shape", 2, shape),
    ("tt_pos", 3, pos),
    ("tt_rel_dist", 3, |e, a, k| pairs(e, a, k, Relation::Dist)),
    ("tt_rel_ori", 3, |e, a, k| pairs(e, a, k, Relation::Ori)),
    ("tt_contact", 2, |e, a, k| {
        pairs(e, a, k, Relation::Touching)
    }),
    ("tt_touched", 2, |e, a, k| pairs(e, a, k, Relation::Touched)),
    ("tt_disp_mag", 2, |e, a, k| displacement(e, a, k, false)),
    ("tt_disp_ori", 2, |e, a, k| displacement(e, a, k, true)),
    ("tt_last_action", 1, last_action),
    ("tt_step", 1, step),
    ("tt_act", 1, act),
    ("tt_imagine", 2, imagine),
];

/// The timeline, created from the program's scene on first use.
fn timeline<'a>(e: &'a mut Engine) -> Result<&'a mut Timeline, Halt> {
    if !e.extension.as_ref().is_some_and(|x| x.is::<Timeline>()) {
        let scene = scene::load(e)?;
        e.extension = Some(Box::new(Timeline::new(scene)));
    }
    Ok(live(e).expect("invariant: just created"))
}

/// The timeline of this grounding, if a `tt_*` call made one.
fn live<'a>(e: &'a mut Engine) -> Option<&'a mut Timeline> {
    e.extension
        .as_mut()
        .and_then(|x| x.downcast_mut::<Timeline>())
}

/// An atom the answers need; the library's source interns every one of them.
fn atom(e: &Engine, text: &str) -> Result<Sym, Halt> {
    e.prog.interner.lookup(text).ok_or_else(|| {
        e.error(
            ErrorClass::UnknownClause,
            "tablog::tabletop::library",
            format!("the atom `{text}` is unknown: load the tabletop library with `:- use_module(library(tabletop)).`"),
        )
    })
}

/// Each row's cells unified with the arguments in turn; `k` runs for every row that matches.
fn emit(e: &mut Engine, args: TermRef, rows: Vec<Vec<Cell>>, k: Cont) -> Res {
    for row in rows {
        let m = e.heap.mark();
        let mut ok = true;
        for (i, &c) in row.iter().enumerate() {
            let t = e.heap.push(c);
            if !e.heap.unify(args + i as u32, t) {
                ok = false;
                break;
            }
        }
        let r = if ok { k(e) } else { Ok(()) };
        e.heap.undo(m);
        r?;
    }
    Ok(())
}

/// The atoms of the names of the objects in the state perception reads now.
fn names(e: &mut Engine) -> Result<Vec<Sym>, Halt> {
    let tl = timeline(e)?;
    let now = tl.now();
    let texts: Vec<String> = tl.states[now]
        .objects
        .iter()
        .map(|o| o.name.clone())
        .collect();
    texts.iter().map(|t| atom(e, t)).collect()
}

fn object(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let rows = names(e)?.into_iter().map(|s| vec![Cell::Atom(s)]).collect();
    emit(e, args, rows, k)
}

fn shape(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let syms = names(e)?;
    let tl = timeline(e)?;
    let now = tl.now();
    let shapes: Vec<&'static str> = tl.states[now]
        .objects
        .iter()
        .map(|o| o.shape.name())
        .collect();
    let mut rows = Vec::new();
    for (s, shape) in syms.into_iter().zip(shapes) {
        rows.push(vec![Cell::Atom(s), Cell::Atom(atom(e, shape)?)]);
    }
    emit(e, args, rows, k)
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

fn pos(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let syms = names(e)?;
    let tl = timeline(e)?;
    let now = tl.now();
    let xy: Vec<(f64, f64)> = tl
        .percepts(now)
        .objects
        .iter()
        .map(|o| (round2(o.xy.x), round2(o.xy.y)))
        .collect();
    let rows = syms
        .into_iter()
        .zip(xy)
        .map(|(s, (x, y))| vec![Cell::Atom(s), Cell::Float(x), Cell::Float(y)])
        .collect();
    emit(e, args, rows, k)
}

#[derive(Clone, Copy)]
enum Relation {
    Dist,
    Ori,
    Touching,
    Touched,
}

/// Relations over ordered pairs of distinct objects.
fn pairs(e: &mut Engine, args: TermRef, k: Cont, rel: Relation) -> Res {
    let syms = names(e)?;
    let tl = timeline(e)?;
    let now = tl.now();
    let n = syms.len();
    let mut rows = Vec::new();
    for i in 0..n {
        for j in 0..n {
            if i == j {
                continue;
            }
            let (a, b) = (Cell::Atom(syms[i]), Cell::Atom(syms[j]));
            match rel {
                Relation::Dist => rows.push(vec![
                    a,
                    b,
                    Cell::Int(i64::from(tl.percepts(now).rel_dist(i, j))),
                ]),
                Relation::Ori => rows.push(vec![
                    a,
                    b,
                    Cell::Int(i64::from(tl.percepts(now).rel_ori(i, j))),
                ]),
                Relation::Touching if tl.percepts(now).touches(i, j) => rows.push(vec![a, b]),
                Relation::Touched if tl.effects(now).is_some_and(|fx| fx.contact(i, j)) => {
                    rows.push(vec![a, b])
                }
                _ => {}
            }
        }
    }
    emit(e, args, rows, k)
}

fn displacement(e: &mut Engine, args: TermRef, k: Cont, orientation: bool) -> Res {
    let syms = names(e)?;
    let tl = timeline(e)?;
    let now = tl.now();
    let Some(fx) = tl.effects(now) else {
        return Ok(());
    };
    let rows = syms
        .into_iter()
        .zip(&fx.disp)
        .filter_map(|(s, d)| match (orientation, d.ori) {
            (false, _) => Some(vec![Cell::Atom(s), Cell::Int(i64::from(d.mag))]),
            (true, Some(o)) => Some(vec![Cell::Atom(s), Cell::Int(i64::from(o))]),
            (true, None) => None,
        })
        .collect();
    emit(e, args, rows, k)
}

fn step(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let now = timeline(e)?.now();
    emit(e, args, vec![vec![Cell::Int(now as i64)]], k)
}

/// Builds an action as a heap term.
fn action_term(e: &mut Engine, action: &Action) -> Result<TermRef, Halt> {
    let verb = atom(e, action.verb())?;
    let mut parts = vec![action.object().to_string()];
    if let Action::Insert(_, s) = action {
        parts.push(s.name().to_string());
    }
    let mut args = Vec::new();
    for p in parts {
        let s = atom(e, &p)?;
        args.push(e.heap.push(Cell::Atom(s)));
    }
    Ok(e.heap.compound(verb, &args))
}

fn last_action(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let tl = timeline(e)?;
    let now = tl.now();
    let Some(action) = now
        .checked_sub(1)
        .map(|i| tl.steps[i].outcome.action.clone())
    else {
        return Ok(());
    };
    let m = e.heap.mark();
    let t = action_term(e, &action)?;
    let r = if e.heap.unify(args, t) { k(e) } else { Ok(()) };
    e.heap.undo(m);
    r
}

/// Reads an action term: `tap(O)`, `push(O)`, `grasp(O)`, `insert(O, Shape)`, all atoms.
fn parse_action(e: &Engine, t: TermRef) -> Result<Action, Halt> {
    let d = e.heap.deref(t);
    let shown = e.show(d);
    let (f, n) = match e.heap.cell(d) {
        Cell::Functor(f, n) => (f, n),
        Cell::Ref(_) => {
            return Err(e.error(
                ErrorClass::CallModeError,
                "tablog::tabletop::instantiation",
                "instantiation error: the action is unbound".into(),
            ))
        }
        _ => return Err(bad_action(e, &shown)),
    };
    let mut parts = Vec::new();
    for i in 1..=n {
        match e.heap.cell(e.heap.deref(d + i)) {
            Cell::Atom(a) => parts.push(e.name(a).to_string()),
            Cell::Ref(_) => {
                return Err(e.error(
                    ErrorClass::CallModeError,
                    "tablog::tabletop::instantiation",
                    format!("instantiation error: the action `{shown}` is not ground"),
                ))
            }
            _ => return Err(bad_action(e, &shown)),
        }
    }
    format!("{}({})", e.name(f), parts.join(", "))
        .parse()
        .map_err(|_| bad_action(e, &shown))
}

fn bad_action(e: &Engine, shown: &str) -> Halt {
    e.error(
        ErrorClass::TypeError,
        "tablog::tabletop::action",
        format!("type error: `{shown}` is not an action (tap(O), push(O), grasp(O) or insert(O, cube|cylinder))"),
    )
}

fn sim_error(e: &Engine, err: &SimError) -> Halt {
    e.error(
        ErrorClass::InvalidValue,
        "tablog::tabletop::sim",
        err.to_string(),
    )
}

/// The identity of the action call whose argument is at `args` (see [`CallSite`] and the
/// crate docs).
fn call_site(e: &mut Engine, args: TermRef) -> CallSite {
    let action = e.keys.encode(&e.heap, args);
    match (e.clause_frames.last(), e.clause_stack.last()) {
        (Some(&(table, base)), Some(&cid)) => {
            let len = e.prog.clauses[cid as usize].template.cells.len() as u32;
            let offset = if (base..base + len).contains(&args) {
                args - base
            } else {
                u32::MAX
            };
            (table, cid, offset, action)
        }
        // A top-level query or evidence goal: it runs once, so its source position and heap
        // address tell its occurrences apart.
        _ => (u32::MAX, e.goal_span.start, args, action),
    }
}

fn act(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    // Not inside findall/3's untabled proof enumeration: that would act a second time.
    e.leave_untabled()?;
    let action = parse_action(e, args)?;
    let site = call_site(e, args);
    let tl = timeline(e)?;
    let (result, replay) = tl.act_once(site, &action);
    match result {
        Ok(i) => {
            let saved = std::mem::replace(&mut tl.view, replay.then_some(i));
            let r = k(e);
            if let Some(tl) = live(e) {
                tl.view = saved;
            }
            r
        }
        Err(SimError::ActionFailed { .. }) => Ok(()),
        Err(err) => Err(sim_error(e, &err)),
    }
}

fn imagine(e: &mut Engine, args: TermRef, k: Cont) -> Res {
    let action = parse_action(e, args)?;
    let tl = timeline(e)?;
    let step = match tl.imagine(&action) {
        Ok(s) => s,
        Err(SimError::ActionFailed { .. }) => return Ok(()),
        Err(err) => return Err(sim_error(e, &err)),
    };
    let (mag, ori, contact) = (
        atom(e, "disp_mag")?,
        atom(e, "disp_ori")?,
        atom(e, "contact")?,
    );
    let objects = &step.outcome.after.objects;
    let syms: Vec<Sym> = objects
        .iter()
        .map(|o| atom(e, &o.name))
        .collect::<Result<_, _>>()?;
    let m = e.heap.mark();
    let mut items = Vec::new();
    for (i, d) in step.effects.disp.iter().enumerate() {
        let o = e.heap.push(Cell::Atom(syms[i]));
        let v = e.heap.push(Cell::Int(i64::from(d.mag)));
        items.push(e.heap.compound(mag, &[o, v]));
        if let Some(s) = d.ori {
            let v = e.heap.push(Cell::Int(i64::from(s)));
            items.push(e.heap.compound(ori, &[o, v]));
        }
    }
    for &(i, j) in &step.effects.contacts {
        let (a, b) = (
            e.heap.push(Cell::Atom(syms[i])),
            e.heap.push(Cell::Atom(syms[j])),
        );
        items.push(e.heap.compound(contact, &[a, b]));
    }
    let list = e.heap.list(&items, None);
    let r = if e.heap.unify(args + 1, list) {
        k(e)
    } else {
        Ok(())
    };
    e.heap.undo(m);
    r
}
