//! The only bridge between the logic and the simulated tabletop (`tablog_sim`): the
//! `library(tabletop)` builtins and the scene loaded from facts, added to a session as an
//! [`Extension`] (the `sim` / `explore` commands that use them live in the `tablog` binary).
//!
//! Input: a program with `scene_object(Name, Shape, X, Y)` facts (cm; optional
//! `scene_option(Key, Value)` facts) and calls of `tt_*` builtins.
//! Output: answers of those builtins (perceptions, effects), and actions carried out on a
//! [`Timeline`] of world states that lives in the grounding engine's extension slot
//! (`Engine::extension`).
//!
//! # When side effects happen (the rule)
//!
//! The world is a timeline S0 → S1 → … : S0 is the scene, and each action executed adds the
//! next state. Grounding is depth-first, left to right, evidence before queries (each in
//! program order), so the grounder first reaches calls in Prolog's program order.
//!
//! 1. **An action call is identified by its call site and its action** ([`CallSite`]): the
//!    call site is the tabled call being evaluated (its variant), the clause, and the position
//!    of the `tt_act` goal's argument in that clause (for a top-level query or evidence term:
//!    its source position and its place on the heap).
//! 2. **The first time** a call identity is reached, the action executes on the *latest*
//!    state (the real world only moves forward) and its outcome is memoised. An action whose
//!    preconditions fail (a blocked grasp, a taken insertion spot) leaves the world alone and
//!    `tt_act` fails; the failure is memoised too.
//! 3. **Any later arrival** at the same identity — a fixpoint re-run of a recursive SCC, a
//!    backtrack into the same clause with the same action, a second derivation of the same
//!    tabled call — *replays* the memo: nothing moves.
//! 4. **Perception and effect builtins read the live world** (the latest state and the last
//!    action), except in the continuation of a replayed action, where they read the state
//!    right after that action and its effects: a re-run derivation sees what it saw the first
//!    time. A fresh action inside such a continuation returns to the live world.
//!
//! So each action happens once per call, in program order, and tabling never replays it.
//! A completed table is never re-run at all (its answers are reused), so a predicate that acts
//! acts once per distinct call variant. `tt_imagine(A, Es)` has no side effect: it runs A on a
//! copy of the state it reads and returns the effects, with the noise the next real action
//! would get, so it predicts that action exactly.
//!
//! The timeline lives for one grounding (`Engine::extension`): every inference starts again
//! from the scene, so `tablog FILE` is reproducible.
//!
//! Noise: action k (the k-th real action) uses the seed `derive(seed, ACTION, k)`; state i is
//! perceived with `derive(seed, SENSE, i)`; both default to off (see `scene_option/2`).

#![forbid(unsafe_code)]

pub mod builtins;
pub mod scene;

use rustc_hash::FxHashMap;
pub use scene::Scene;
use tablog_core::ground::builtins::Extension;
use tablog_core::ground::heap::KeyId;
use tablog_sim::actions::{execute, Action, Noise, Outcome};
use tablog_sim::perception::{effects, percepts, Effects, Percepts, SensorNoise};
use tablog_sim::rng::{derive, Rng};
use tablog_sim::{world, SimError, State};

const ACTION_STREAM: u64 = 0xac7;
const SENSE_STREAM: u64 = 0x5e5e;

/// The `tt_*` builtins and `library(tabletop)`, to add to a session's builtins.
pub fn extension() -> Extension {
    Extension {
        builtins: builtins::TABLE,
        libraries: &[("tabletop", include_str!("../tabletop.pl"))],
    }
}

/// The identity of one action call (see the module docs), from the engine's innermost
/// `clause_frames` and `clause_stack` entries: inside a clause, the tabled call's variant key,
/// the clause id, and the offset of the action argument in the clause's instance (`u32::MAX`
/// when the argument was built elsewhere); for a top-level query or evidence goal, `u32::MAX`,
/// the goal's source offset, and the argument's heap address. Last, the action term's key.
pub type CallSite = (u32, u32, u32, KeyId);

/// One executed action.
#[derive(Clone, Debug)]
pub struct Step {
    pub outcome: Outcome,
    pub effects: Effects,
}

/// The world's history during one grounding.
#[derive(Debug)]
pub struct Timeline {
    pub scene: Scene,
    /// `states[0]` is the scene; `states[k]` the state after step k.
    pub states: Vec<State>,
    /// `steps[k - 1]` made `states[k]`.
    pub steps: Vec<Step>,
    percepts: Vec<Option<Percepts>>,
    memo: FxHashMap<CallSite, Result<usize, SimError>>,
    /// The step being replayed, whose continuation reads the world as of that step.
    pub view: Option<usize>,
}

impl Timeline {
    pub fn new(scene: Scene) -> Timeline {
        let states = vec![scene.state.clone()];
        Timeline {
            scene,
            states,
            steps: Vec::new(),
            percepts: vec![None],
            memo: FxHashMap::default(),
            view: None,
        }
    }

    /// The index of the state that perception reads now.
    pub fn now(&self) -> usize {
        self.view.unwrap_or(self.states.len() - 1)
    }

    fn sensor(&self, state: usize) -> SensorNoise {
        SensorNoise {
            sigma_cm: self.scene.sensor_sigma_cm,
            seed: derive(self.scene.seed, SENSE_STREAM, state as u64),
        }
    }

    /// The percepts of state `i` (computed once).
    pub fn percepts(&mut self, i: usize) -> &Percepts {
        if self.percepts[i].is_none() {
            let touching = world::touching(&self.states[i]);
            self.percepts[i] = Some(percepts(&self.states[i], touching, &self.sensor(i)));
        }
        self.percepts[i].as_ref().expect("invariant: just computed")
    }

    /// The effects of the action that produced state `i` (None for the scene itself).
    pub fn effects(&self, i: usize) -> Option<&Effects> {
        i.checked_sub(1).map(|k| &self.steps[k].effects)
    }

    /// Runs `action` on state `from` as the `k`-th action, without recording it.
    fn simulate(&self, from: usize, k: usize, action: &Action) -> Result<Step, SimError> {
        let noise = Noise::scaled(self.scene.action_noise);
        let mut rng = Rng::new(derive(self.scene.seed, ACTION_STREAM, k as u64));
        let outcome = execute(&self.states[from], action, &noise, &mut rng)?;
        let effects = effects(&outcome, &self.sensor(from), &self.sensor(k));
        Ok(Step { outcome, effects })
    }

    /// Executes an action on the latest state; returns the new state's index.
    pub fn execute(&mut self, action: &Action) -> Result<usize, SimError> {
        let latest = self.states.len() - 1;
        let step = self.simulate(latest, latest + 1, action)?;
        self.states.push(step.outcome.after.clone());
        self.steps.push(step);
        self.percepts.push(None);
        Ok(self.states.len() - 1)
    }

    /// The memoised result of an action call, executing it on first sight.
    /// Returns (the step's state index or the failure, whether this was a replay).
    pub fn act_once(&mut self, site: CallSite, action: &Action) -> (Result<usize, SimError>, bool) {
        if let Some(r) = self.memo.get(&site) {
            return (r.clone(), true);
        }
        let r = self.execute(action);
        self.memo.insert(site, r.clone());
        (r, false)
    }

    /// What `action` would do from the state perception reads now.
    pub fn imagine(&self, action: &Action) -> Result<Step, SimError> {
        let now = self.now();
        self.simulate(now, now + 1, action)
    }
}
