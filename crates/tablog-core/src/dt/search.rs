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
use crate::circuit::bdd::{BddRef, FALSE, TERMINAL, TRUE};
use crate::circuit::Circuit;

/// Relative tolerance under which two scores count as tied.
const TIE: f64 = 1e-12;

/// Bounds are computed only above subtrees with at least this many free decisions.
const MIN_FREE_TO_BOUND: usize = 2;

/// A flat copy of the part of the circuit one component needs, children before parents.
struct Flat {
    lo: Vec<u32>,
    hi: Vec<u32>,
    /// Weight of the node's variable (chance nodes).
    weight: Vec<f64>,
    /// Index (in search order) of the node's decision, or `u32::MAX` for chance nodes.
    decision: Vec<u32>,
    /// `band[k]..band[k+1]`: the nodes re-evaluated after fixing search decision `k`
    /// (`band[0]` starts the nodes below every decision).
    band: Vec<usize>,
}

const CHANCE: u32 = u32::MAX;

impl Flat {
    /// Copies the nodes reachable from `roots`; `search_levels` are the component's decision
    /// levels, deepest first. Returns the flat circuit and the flat index of each root.
    fn new(circuit: &Circuit, roots: &[BddRef], search_levels: &[u32]) -> (Flat, Vec<u32>) {
        let bdd = &circuit.bdd;
        let seen = bdd.reachable(roots);
        let mut order: Vec<u32> = (2..bdd.nodes.len() as u32)
            .filter(|&i| seen[i as usize])
            .collect();
        // Deepest level first: children always lie deeper than their parents.
        order.sort_by_key(|&i| std::cmp::Reverse(bdd.nodes[i as usize].level));
        let mut index = vec![u32::MAX; bdd.nodes.len()];
        index[FALSE as usize] = 0;
        index[TRUE as usize] = 1;
        let mut flat = Flat {
            lo: vec![0, 1],
            hi: vec![0, 1],
            weight: vec![0.0, 0.0],
            decision: vec![CHANCE, CHANCE],
            band: Vec::new(),
        };
        let mut search_index = rustc_hash::FxHashMap::default();
        for (k, &l) in search_levels.iter().enumerate() {
            search_index.insert(l, k as u32);
        }
        for &i in &order {
            let n = bdd.nodes[i as usize];
            index[i as usize] = flat.lo.len() as u32;
            flat.lo.push(index[n.lo as usize]);
            flat.hi.push(index[n.hi as usize]);
            flat.weight.push(circuit.vars[n.level as usize].weight);
            flat.decision
                .push(search_index.get(&n.level).copied().unwrap_or(CHANCE));
        }
        // Band boundaries: the first flat node at or above each decision level.
        let levels: Vec<u32> = order.iter().map(|&i| bdd.nodes[i as usize].level).collect();
        let start_of = |l: u32| 2 + levels.partition_point(|&x| x > l);
        flat.band.push(2);
        for &l in search_levels {
            flat.band.push(start_of(l));
        }
        flat.band.push(flat.lo.len());
        let mapped = roots.iter().map(|&r| index[r as usize]).collect();
        debug_assert!(levels.iter().all(|&l| l != TERMINAL));
        (flat, mapped)
    }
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
}

struct Search {
    flat: Flat,
    /// Exact values with the fixed decisions; upper and lower bounds over the free ones.
    value: Vec<f64>,
    upper: Vec<f64>,
    lower: Vec<f64>,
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
}

impl Search {
    fn eval_band(&mut self, k: usize) {
        let f = &self.flat;
        for i in f.band[k]..f.band[k + 1] {
            let (lo, hi) = (f.lo[i] as usize, f.hi[i] as usize);
            let v = match f.decision[i] {
                CHANCE => f.weight[i] * self.value[hi] + (1.0 - f.weight[i]) * self.value[lo],
                d if self.sigma[d as usize] => self.value[hi],
                _ => self.value[lo],
            };
            self.value[i] = v;
            self.upper[i] = v;
            self.lower[i] = v;
        }
    }

    /// Bounds for the bands above `k` with the decisions there free.
    fn bound_bands(&mut self, k: usize) {
        let f = &self.flat;
        for i in f.band[k + 1]..f.band[f.band.len() - 1] {
            let (lo, hi) = (f.lo[i] as usize, f.hi[i] as usize);
            // Only free decisions lie above band `k`: the fixed ones are all deeper.
            if f.decision[i] == CHANCE {
                let w = f.weight[i];
                self.upper[i] = w * self.upper[hi] + (1.0 - w) * self.upper[lo];
                self.lower[i] = w * self.lower[hi] + (1.0 - w) * self.lower[lo];
            } else {
                self.upper[i] = self.upper[hi].max(self.upper[lo]);
                self.lower[i] = self.lower[hi].min(self.lower[lo]);
            }
        }
    }

    fn bound(&self) -> f64 {
        if self.upper[self.evidence as usize] <= 0.0
            || self
                .violations
                .iter()
                .any(|&v| self.lower[v as usize] > 0.0)
        {
            return f64::NEG_INFINITY;
        }
        let numerator: f64 = self
            .utilities
            .iter()
            .map(|&(r, w)| {
                if w > 0.0 {
                    w * self.upper[r as usize]
                } else {
                    w * self.lower[r as usize]
                }
            })
            .sum();
        let (zl, zu) = (
            self.lower[self.evidence as usize],
            self.upper[self.evidence as usize],
        );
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

    fn dfs(&mut self, k: usize) {
        let last = k + 1 == self.sigma.len();
        for v in [false, true] {
            self.sigma[k] = v;
            if !self.exclusive_ok(k) {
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
            self.dfs(k + 1);
        }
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
) -> Optimum {
    let levels: Vec<u32> = component
        .decisions
        .iter()
        .map(|&d| decisions[d].level)
        .collect();
    let mut roots = vec![component.evidence];
    roots.extend(component.utilities.iter().map(|&(r, _)| r));
    roots.extend(&component.violations);
    let (flat, mapped) = Flat::new(circuit, &roots, &levels);
    let n = flat.lo.len();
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
    let mut search = Search {
        flat,
        upper: value.clone(),
        lower: value.clone(),
        value,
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
    };
    search.eval_band(0);
    let local = search.local_search();
    if local > f64::NEG_INFINITY {
        search.offer(local);
    }
    if exact && m > 0 {
        search.dfs(0);
    }
    match search.best {
        Some((score, values)) => Optimum {
            values,
            score,
            leaves: search.leaves,
        },
        None => Optimum {
            values: vec![false; m],
            score: f64::NEG_INFINITY,
            leaves: search.leaves,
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
