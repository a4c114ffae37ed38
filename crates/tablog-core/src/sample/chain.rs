//! Metropolis–Hastings: a ground program with evidence → a Markov chain over the worlds that
//! satisfy the evidence, whose samples estimate `P(q | e)`.
//!
//! **Start**: a world with the evidence, drawn by rejection or, when the evidence is too
//! improbable for that, found by a local search over the choices (WalkSAT's moves: take an
//! evidence atom the world contradicts, a group below it, and the head of that group that
//! contradicts the fewest evidence atoms, or now and then a random one).
//!
//! **Steps**: pick a block of groups (one group; all the groups below one evidence atom; or
//! three groups at random), draw the block again from its prior, and keep the new world if it
//! satisfies the evidence, else try again (up to a few times, then stay). The block is chosen
//! without looking at the world and drawn from the prior, so the acceptance ratio of
//! Metropolis–Hastings is 1 for every world with the evidence and 0 for the others, and the
//! repeated tries make a step a draw of the block from its conditional given the rest: the
//! chain leaves `P(w | e)` invariant. Drawing all the groups below one evidence atom moves
//! between its explanations (a fault or a false alarm) in one step.
//!
//! A sample is taken every `n / 4` moves (`n` the movable groups, 1 to 16 moves), so that
//! consecutive samples are less alike; standard errors come from batch means ([`super::Samples::batches`]).

use super::{improbable_evidence, record, Method, SampleOptions, Samples, Worlds};
use crate::diagnostics::Diagnostic;
use crate::ground::ground_program::{GroundProgram, NodeId};
use crate::pyrandom::PyRandom;

/// Tries of one block before the chain stays where it is.
const TRIES: usize = 20;
/// Batches of the batch-means standard error.
const BATCHES: usize = 20;

pub(super) fn sample(
    worlds: &mut Worlds,
    options: &SampleOptions,
) -> Result<Samples, Vec<Diagnostic>> {
    let gp = worlds.gp;
    let mut out = worlds.samples(Method::MetropolisHastings);
    let mut rng = PyRandom::new(options.seed);
    // Only groups with a choice to make move.
    let movable: Vec<u32> = worlds
        .groups
        .iter()
        .copied()
        .filter(|&g| heads(gp, g).len() > 1)
        .collect();
    // Per evidence atom, the movable groups below it.
    let cone_of: Vec<Vec<u32>> = gp
        .evidence
        .iter()
        .map(|(t, _)| {
            t.lit
                .map_or(Vec::new(), |l| groups_below(gp, l.node(), &movable))
        })
        .collect();
    start(worlds, options, &mut rng, &cone_of, &mut out)?;
    let cones: Vec<Vec<u32>> = cone_of.into_iter().filter(|c| !c.is_empty()).collect();
    out.batch = options.samples.div_ceil(BATCHES).max(1);
    out.batches = vec![Vec::new(); worlds.queries.len()];
    // Block moves between two samples: a quarter of the movable groups, 1 to 16.
    let moves = (movable.len() / 4).clamp(1, 16);
    let mut step = 0usize;
    let mut old: Vec<(u32, u32)> = Vec::new();
    let mut block: Vec<u32> = Vec::new();
    while out.accepted < options.samples {
        worlds.check_budget(options, &out)?;
        for _ in 0..moves {
            if movable.is_empty() {
                // Nothing is uncertain: every sample is the one world.
                break;
            }
            pick_block(&mut rng, &movable, &cones, &mut block);
            old.clear();
            old.extend(block.iter().map(|&g| (g, worlds.chosen[g as usize])));
            let mut moved = false;
            for _ in 0..TRIES {
                for &g in &block {
                    worlds.chosen[g as usize] = draw_head(gp, g, &mut rng);
                }
                worlds.evaluate();
                if worlds.violations() == 0 {
                    moved = true;
                    break;
                }
                out.rejected += 1;
                worlds.check_budget(options, &out)?;
            }
            if !moved {
                for &(g, h) in &old {
                    worlds.chosen[g as usize] = h;
                }
                worlds.evaluate();
            }
        }
        step += 1;
        if step <= options.burn_in {
            continue;
        }
        let values = worlds.query_values();
        let batch = out.accepted / out.batch;
        for (i, &v) in values.iter().enumerate() {
            let counts = &mut out.batches[i];
            if counts.len() <= batch {
                counts.resize(batch + 1, 0);
            }
            counts[batch] += u32::from(v);
        }
        record(&mut out, &values, 1.0);
        if options.keep_worlds {
            let prior = worlds.prior();
            out.worlds.push(worlds.world(prior));
        }
    }
    // Only whole batches enter the standard error.
    let whole = out.accepted / out.batch;
    for counts in &mut out.batches {
        counts.truncate(whole);
    }
    Ok(out)
}

/// The outcomes a group can draw (with a positive probability), none included.
fn heads(gp: &GroundProgram, g: u32) -> Vec<u32> {
    let group = &gp.groups[g as usize];
    group
        .outcomes()
        .filter(|&h| group.outcome_probability(h) > 0.0)
        .collect()
}

fn draw_head(gp: &GroundProgram, g: u32, rng: &mut PyRandom) -> u32 {
    gp.groups[g as usize].pick(rng.random()).0
}

/// The movable groups below a node.
fn groups_below(gp: &GroundProgram, root: NodeId, movable: &[u32]) -> Vec<u32> {
    let (_, mut groups) = gp.cone([root]);
    groups.retain(|g| movable.binary_search(g).is_ok());
    groups
}

fn below(rng: &mut PyRandom, n: usize) -> usize {
    ((rng.random() * n as f64) as usize).min(n.saturating_sub(1))
}

/// A block of groups to draw again, chosen without looking at the world.
fn pick_block(rng: &mut PyRandom, movable: &[u32], cones: &[Vec<u32>], block: &mut Vec<u32>) {
    block.clear();
    let u = rng.random();
    if !cones.is_empty() && u < 0.4 {
        let cone = &cones[below(rng, cones.len())];
        if cone.len() <= 32 {
            block.extend_from_slice(cone);
        } else {
            // A large cone: a random eighth of it, at least a few groups.
            for _ in 0..(cone.len() / 8).max(4) {
                block.push(cone[below(rng, cone.len())]);
            }
        }
    } else if u < 0.9 || movable.len() < 3 {
        block.push(movable[below(rng, movable.len())]);
    } else {
        for _ in 0..3 {
            block.push(movable[below(rng, movable.len())]);
        }
    }
    block.sort_unstable();
    block.dedup();
}

/// Puts the chain on a world with the evidence.
fn start(
    worlds: &mut Worlds,
    options: &SampleOptions,
    rng: &mut PyRandom,
    cone_of: &[Vec<u32>],
    out: &mut Samples,
) -> Result<(), Vec<Diagnostic>> {
    let gp = worlds.gp;
    let groups = worlds.groups.clone();
    for _ in 0..1000.min(options.max_rejections.max(1)) {
        super::draw(gp, &groups, rng, &mut worlds.chosen);
        worlds.evaluate();
        if worlds.violations() == 0 {
            return Ok(());
        }
        out.rejected += 1;
    }
    // Local search from the last world.
    let evidence: Vec<usize> = (0..gp.evidence.len())
        .filter(|&i| gp.evidence[i].0.lit.is_some())
        .collect();
    let mut violations = worlds.violations();
    for _ in 0..options.max_rejections {
        if violations == 0 {
            return Ok(());
        }
        worlds.check_budget(options, out)?;
        let failing: Vec<usize> = evidence
            .iter()
            .copied()
            .filter(|&i| {
                let (t, v) = &gp.evidence[i];
                worlds.holds(t.lit) != *v && !cone_of[i].is_empty()
            })
            .collect();
        let Some(&e) = failing.get(below(rng, failing.len().max(1))) else {
            break;
        };
        let cone = &cone_of[e];
        let g = cone[below(rng, cone.len())];
        let options_of_g = heads(gp, g);
        if rng.random() < 0.2 {
            worlds.chosen[g as usize] = options_of_g[below(rng, options_of_g.len())];
            worlds.evaluate();
            violations = worlds.violations();
            continue;
        }
        let mut best = (usize::MAX, worlds.chosen[g as usize]);
        for &h in &options_of_g {
            worlds.chosen[g as usize] = h;
            worlds.evaluate();
            let v = worlds.violations();
            if v < best.0 || (v == best.0 && rng.random() < 0.5) {
                best = (v, h);
            }
        }
        worlds.chosen[g as usize] = best.1;
        worlds.evaluate();
        violations = worlds.violations();
    }
    if violations == 0 {
        return Ok(());
    }
    Err(vec![improbable_evidence(gp, out.rejected, 0)])
}
