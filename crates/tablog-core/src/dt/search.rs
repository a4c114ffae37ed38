//! The exact MEU search: circuit (any variable order, decisions as free variables) → the
//! optimal strategy, by branch and bound over the decisions with incremental evaluation.
//!
//! 1. **Components.** Without evidence that depends on the decisions, the expected utility is
//!    a sum of terms `r_u · P(u | σ)`, each depending only on the decisions in its circuit's
//!    support. Decisions linked through a shared utility, a constraint or a decision AD form a
//!    component; components are optimised separately and their optima added.
//! 2. **Bands.** Within a component the decisions are fixed deepest level first. The circuit's
//!    nodes, sorted by level, fall into bands between consecutive decision levels; once the
//!    decisions below a band are fixed its values are final, so fixing one more decision
//!    re-evaluates only the band above it. A leaf (a complete strategy) costs the top band.
//! 3. **Bounds.** At every inner search node the bands still open are evaluated twice more,
//!    maximising and minimising over the free decisions instead of summing: every utility's
//!    probability, the evidence's and the constraints' lie between the two, which bounds the
//!    best score below this node. Subtrees whose bound cannot reach the incumbent (found first
//!    by local search) are skipped, as are those that break a decision AD's exactly-one rule.
//!
//! Among optimal strategies the lexicographically smallest (0 before 1) in the decisions'
//! program order is returned, like the first optimum of ProbLog's enumeration.

use super::{Decision, Exclusive};
use crate::circuit::bdd::BddRef;
use crate::circuit::Circuit;
use crate::evaluate::bounds::Bounds;
use crate::evaluate::flat::{self, Flat};
use crate::evaluate::semiring::Probability;

/// Relative tolerance under which two scores count as tied.
const TIE: f64 = 1e-12;

/// Bounds are computed only above subtrees with at least this many free decisions.
const MIN_FREE_TO_BOUND: usize = 2;

/// The nodes of `flat` (deepest level first) re-evaluated after fixing each decision:
/// `band[k]..band[k+1]` for search decision `k − 1` (`band[0]` starts the nodes below every
/// decision), for the decision `levels` deepest first.
fn bands(flat: &Flat, levels: &[u32]) -> Vec<usize> {
    // The first flat node at or above each decision level.
    let start_of = |l: u32| 2 + flat.nodes[2..].partition_point(|n| n.level > l);
    let mut band = vec![2];
    band.extend(levels.iter().map(|&l| start_of(l)));
    band.push(flat.len());
    band
}

/// One component's problem: its decisions in search order and its roots.
pub struct Component {
    /// Decisions (indices into the solver's decision list), deepest level first.
    pub decisions: Vec<usize>,
    /// `(root, reward)` of its utilities.
    pub utilities: Vec<(BddRef, f64)>,
    pub violations: Vec<BddRef>,
    /// The evidence root it divides by (TRUE when the evidence depends on other decisions).
    pub evidence: BddRef,
}

/// The best strategy of one component and how many leaves the search evaluated.
pub struct Optimum {
    /// Value of each of the component's decisions (in `Component::decisions` order).
    pub values: Vec<bool>,
    /// Best `Σ r_u P(u ∧ e | σ) / P(e | σ)` over the component's utilities.
    pub score: f64,
    pub leaves: usize,
    /// False if the branch and bound was stopped by its limits before it proved the optimum.
    pub complete: bool,
    /// An upper bound on the component's optimum: the score when complete, else the largest
    /// of the score and the bounds of the subtrees the stopped search left unexplored.
    pub upper: f64,
}

struct Search {
    /// The component's circuit, deepest level first, and its bands.
    flat: Flat,
    band: Vec<usize>,
    /// The level of each search decision.
    levels: Vec<u32>,
    /// By level: the chance variables' weights, and 1 or 0 for each decision as `sigma` fixes
    /// it (set when its band is evaluated).
    weights: Vec<f64>,
    /// By level: whether it is one of the component's decisions.
    decision: Vec<bool>,
    /// Exact values with the fixed decisions; `(upper, lower)` bounds over the free ones.
    value: Vec<f64>,
    bounds: Vec<(f64, f64)>,
    sigma: Vec<bool>,
    evidence: u32,
    utilities: Vec<(u32, f64)>,
    violations: Vec<u32>,
    /// Decision ADs (members as search indices), and for each decision its AD.
    exclusive: Vec<(Vec<u32>, Exclusive)>,
    group_of: Vec<Option<usize>>,
    /// Rank of each search decision in program order (for the tie-break).
    rank: Vec<usize>,
    best: Option<(f64, Vec<bool>)>,
    leaves: usize,
    /// Per depth: bounds computed, and how many of them pruned.
    bound_tries: Vec<usize>,
    bound_prunes: Vec<usize>,
    /// Nodes of the branch and bound visited, and whether its limits stopped it.
    visited: u64,
    stopped: bool,
    /// The largest bound of a subtree left unexplored when the search stopped.
    unexplored_bound: f64,
}

impl Search {
    /// Evaluates band `k` exactly, in the probability semiring with the decision below it
    /// (the band's only one) fixed as in `sigma`; its bounds are its values.
    fn eval_band(&mut self, k: usize) {
        if k > 0 {
            self.weights[self.levels[k - 1] as usize] = if self.sigma[k - 1] { 1.0 } else { 0.0 };
        }
        let range = self.band[k]..self.band[k + 1];
        let s = Probability {
            weights: &self.weights,
        };
        flat::sweep_range(&self.flat, &s, &mut self.value, range.clone());
        for i in range {
            self.bounds[i] = (self.value[i], self.value[i]);
        }
    }

    /// Bounds for the bands above `k` with the decisions there free.
    fn bound_bands(&mut self, k: usize) {
        // Only free decisions lie above band `k`: the fixed ones are all deeper.
        let range = self.band[k + 1]..self.band[self.band.len() - 1];
        let s = Bounds {
            weights: &self.weights,
            decision: &self.decision,
        };
        flat::sweep_range(&self.flat, &s, &mut self.bounds, range);
    }

    fn bound(&self) -> f64 {
        let (zu, zl) = self.bounds[self.evidence as usize];
        if zu <= 0.0
            || self
                .violations
                .iter()
                .any(|&v| self.bounds[v as usize].1 > 0.0)
        {
            return f64::NEG_INFINITY;
        }
        let numerator: f64 = self
            .utilities
            .iter()
            .map(|&(r, w)| {
                let (upper, lower) = self.bounds[r as usize];
                if w > 0.0 {
                    w * upper
                } else {
                    w * lower
                }
            })
            .sum();
        if numerator >= 0.0 {
            if zl > 0.0 {
                numerator / zl
            } else {
                f64::INFINITY
            }
        } else {
            numerator / zu
        }
    }

    fn leaf_score(&self) -> Option<f64> {
        let z = self.value[self.evidence as usize];
        if z <= 0.0
            || self
                .violations
                .iter()
                .any(|&v| self.value[v as usize] > 0.0)
        {
            return None;
        }
        Some(
            self.utilities
                .iter()
                .map(|&(r, w)| w * self.value[r as usize])
                .sum::<f64>()
                / z,
        )
    }

    fn tolerance(&self, s: f64) -> f64 {
        TIE * s.abs().max(1.0)
    }

    /// True when `a` precedes `b` in program order (lexicographic, 0 before 1).
    fn precedes(&self, a: &[bool], b: &[bool]) -> bool {
        let mut by_rank: Vec<usize> = (0..a.len()).collect();
        by_rank.sort_by_key(|&k| self.rank[k]);
        by_rank
            .iter()
            .find(|&&k| a[k] != b[k])
            .is_some_and(|&k| !a[k])
    }

    fn offer(&mut self, s: f64) {
        self.leaves += 1;
        let better = match &self.best {
            None => true,
            Some((b, v)) => {
                s > b + self.tolerance(*b)
                    || (s >= b - self.tolerance(*b) && self.precedes(&self.sigma, v))
            }
        };
        if better {
            self.best = Some((s, self.sigma.clone()));
        }
    }

    /// Whether fixing decision `k` keeps every exactly-one group satisfiable.
    fn exclusive_ok(&self, k: usize) -> bool {
        let Some(g) = self.group_of[k] else {
            return true;
        };
        let (members, group) = &self.exclusive[g];
        let ones = members
            .iter()
            .filter(|&&m| (m as usize) <= k && self.sigma[m as usize])
            .count();
        let open = members.iter().filter(|&&m| (m as usize) > k).count();
        // Still admissible if the open members can complete it.
        ones <= 1 && (open > 0 || group.admits(ones))
    }

    /// Whether to bound below decision `k`: a bound costs about one evaluation of the open
    /// bands, so it is skipped near the leaves (where it costs as much as the subtree) and at
    /// depths where it has rarely pruned so far.
    fn worth_bounding(&self, k: usize) -> bool {
        let free = self.sigma.len() - k - 1;
        let (tries, prunes) = (self.bound_tries[k], self.bound_prunes[k]);
        free >= MIN_FREE_TO_BOUND && (tries < 32 || prunes * 20 >= tries)
    }

    fn dfs(&mut self, k: usize, limits: &super::SearchLimits) {
        self.visited += 1;
        if (self.visited.is_multiple_of(1024) && limits.expired())
            || limits.max_visits.is_some_and(|m| self.visited > m)
        {
            self.stopped = true;
        }
        if self.stopped {
            self.unexplored(k);
            return;
        }
        let last = k + 1 == self.sigma.len();
        for v in [false, true] {
            self.sigma[k] = v;
            if !self.exclusive_ok(k) {
                continue;
            }
            if self.stopped {
                // The search stopped inside the `false` subtree: this sibling is unexplored.
                self.eval_band(k + 1);
                self.unexplored(k + 1);
                continue;
            }
            self.eval_band(k + 1);
            if last {
                if let Some(s) = self.leaf_score() {
                    self.offer(s);
                }
                continue;
            }
            if self.worth_bounding(k) {
                self.bound_bands(k + 1);
                let bound = self.bound();
                let promising = match &self.best {
                    None => bound > f64::NEG_INFINITY,
                    Some((b, _)) => bound >= b - self.tolerance(*b),
                };
                self.bound_tries[k] += 1;
                if !promising {
                    self.bound_prunes[k] += 1;
                    continue;
                }
            }
            self.dfs(k + 1, limits);
        }
    }
}

impl Search {
    /// Notes the bound of a subtree the stopped search leaves unexplored (decisions below `k`
    /// fixed, the bands up to `k` evaluated): the optimum is at most the incumbent or one of
    /// these.
    fn unexplored(&mut self, k: usize) {
        self.bound_bands(k);
        self.unexplored_bound = self.unexplored_bound.max(self.bound());
    }
}

/// Optimises one component: local search from `start` (values in search order), then — when
/// `exact` — branch and bound with the local optimum as the first incumbent.
pub fn optimise(
    circuit: &Circuit,
    decisions: &[Decision],
    exclusive: &[Exclusive],
    component: &Component,
    start: Vec<bool>,
    exact: bool,
    limits: &super::SearchLimits,
) -> Optimum {
    let levels: Vec<u32> = component
        .decisions
        .iter()
        .map(|&d| decisions[d].level)
        .collect();
    let mut roots = vec![component.evidence];
    roots.extend(component.utilities.iter().map(|&(r, _)| r));
    roots.extend(&component.violations);
    let flat = Flat::deepest_first(circuit, &roots);
    let band = bands(&flat, &levels);
    let mapped = flat.roots.clone();
    let n = flat.len();
    let m = component.decisions.len();
    let level_to_search: rustc_hash::FxHashMap<u32, u32> = levels
        .iter()
        .enumerate()
        .map(|(k, &l)| (l, k as u32))
        .collect();
    // The component's decision ADs (an AD lies wholly inside one component).
    let exclusive: Vec<(Vec<u32>, Exclusive)> = exclusive
        .iter()
        .filter(|g| level_to_search.contains_key(&g.levels[0]))
        .map(|g| {
            (
                g.levels.iter().map(|l| level_to_search[l]).collect(),
                g.clone(),
            )
        })
        .collect();
    let mut group_of = vec![None; m];
    for (g, (members, _)) in exclusive.iter().enumerate() {
        for &k in members {
            group_of[k as usize] = Some(g);
        }
    }
    let mut value = vec![0.0; n];
    value[1] = 1.0;
    let mut bounds = vec![(0.0, 0.0); n];
    bounds[1] = (1.0, 1.0);
    let mut decision = vec![false; circuit.vars.len()];
    for &l in &levels {
        decision[l as usize] = true;
    }
    let mut search = Search {
        flat,
        band,
        weights: circuit.vars.iter().map(|v| v.weight).collect(),
        decision,
        levels,
        value,
        bounds,
        sigma: start,
        evidence: mapped[0],
        utilities: component
            .utilities
            .iter()
            .zip(&mapped[1..])
            .map(|(&(_, w), &r)| (r, w))
            .collect(),
        violations: mapped[1 + component.utilities.len()..].to_vec(),
        exclusive,
        group_of,
        rank: component.decisions.clone(),
        best: None,
        leaves: 0,
        bound_tries: vec![0; m],
        bound_prunes: vec![0; m],
        visited: 0,
        stopped: false,
        unexplored_bound: f64::NEG_INFINITY,
    };
    search.eval_band(0);
    let local = search.local_search();
    if local > f64::NEG_INFINITY {
        search.offer(local);
    }
    if exact && m > 0 {
        search.dfs(0, limits);
    }
    let complete = !search.stopped;
    let best_score = search.best.as_ref().map_or(f64::NEG_INFINITY, |b| b.0);
    let upper = if complete {
        best_score
    } else {
        search.unexplored_bound.max(best_score)
    };
    match search.best {
        Some((score, values)) => Optimum {
            values,
            score,
            leaves: search.leaves,
            complete,
            upper,
        },
        None => Optimum {
            values: vec![false; m],
            score: f64::NEG_INFINITY,
            leaves: search.leaves,
            complete,
            upper,
        },
    }
}

impl Search {
    /// Re-evaluates every band from decision `k` up.
    fn eval_from(&mut self, k: usize) {
        for j in k..self.sigma.len() {
            self.eval_band(j + 1);
        }
    }

    /// The score of the complete strategy in `sigma` (bands already evaluated).
    fn complete_score(&self) -> f64 {
        let admissible = self.exclusive.iter().all(|(members, g)| {
            g.admits(members.iter().filter(|&&k| self.sigma[k as usize]).count())
        });
        if !admissible {
            return f64::NEG_INFINITY;
        }
        self.leaf_score().unwrap_or(f64::NEG_INFINITY)
    }

    /// Greedy single flips in program order until a full round brings no improvement, as
    /// ProbLog's local search does; choosing a head of a decision AD clears its other heads.
    /// Leaves the local optimum in `sigma` and returns its score.
    fn local_search(&mut self) -> f64 {
        let m = self.sigma.len();
        for (members, g) in &self.exclusive {
            if !g.admits(members.iter().filter(|&&k| self.sigma[k as usize]).count()) {
                members.iter().for_each(|&k| self.sigma[k as usize] = false);
                // The AD's first head in program order (not by level: the variable order
                // must not change the start, nor the local optimum reached from it).
                let first = members
                    .iter()
                    .copied()
                    .min_by_key(|&k| self.rank[k as usize])
                    .expect("invariant: an AD has heads");
                self.sigma[first as usize] = g.exactly;
            }
        }
        self.eval_from(0);
        let mut best = self.complete_score();
        self.leaves += 1;
        let mut by_rank: Vec<usize> = (0..m).collect();
        by_rank.sort_by_key(|&k| self.rank[k]);
        let mut last_update = None;
        'rounds: loop {
            let mut improved = false;
            for &k in &by_rank {
                if last_update == Some(k) {
                    break 'rounds;
                }
                let saved = self.sigma.clone();
                self.sigma[k] = !self.sigma[k];
                let mut lowest = k;
                if self.sigma[k] {
                    if let Some(g) = self.group_of[k] {
                        for &o in &self.exclusive[g].0 {
                            if o as usize != k && self.sigma[o as usize] {
                                self.sigma[o as usize] = false;
                                lowest = lowest.min(o as usize);
                            }
                        }
                    }
                }
                self.eval_from(lowest);
                let s = self.complete_score();
                self.leaves += 1;
                if s > best {
                    best = s;
                    last_update = Some(k);
                    improved = true;
                } else {
                    self.sigma = saved;
                    self.eval_from(lowest);
                }
            }
            if !improved {
                break;
            }
        }
        best
    }
}
