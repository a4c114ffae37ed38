//! The elimination order: a tree decomposition of the factor graph's interaction graph, the
//! narrower of the greedy min-fill rule's (eliminate the variable whose neighbours need the
//! fewest new edges, ties to the smallest table) and a breadth-first sweep's, refused when a
//! table would exceed the budget.

use super::factor::{Factor, VarId};
use rustc_hash::FxHashSet;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Neighbourhoods larger than this are not scored exactly (their fill is taken as the most
/// possible): scoring is quadratic in the degree.
const EXACT_DEGREE: usize = 96;

/// Every variable of `domains` in elimination order: the narrower of the greedy min-fill
/// order and a breadth-first sweep from a peripheral variable (greedy rules go astray on
/// grids, where the sweep's layers are as narrow as a row); `Err(log2 entries)` of the
/// widest table when both need one over `max_table` entries.
pub(super) fn elimination_order(
    domains: &[u32],
    factors: &[Factor],
    max_table: usize,
    stop: &dyn Fn() -> bool,
) -> Result<Vec<VarId>, OrderStop> {
    let adjacent = interaction_graph(domains.len(), factors);
    let limit = (max_table as f64).log2();
    // The greedy order knows its own width; the sweep's is simulated, stopping once it is
    // no narrower.
    let greedy = match greedy_min_fill(domains, adjacent.clone(), limit, stop) {
        Ok(found) => Some(found),
        Err(OrderStop::Stopped) => return Err(OrderStop::Stopped),
        Err(OrderStop::TooWide(_)) => None,
    };
    let bound = greedy.as_ref().map_or(limit, |(w, _)| w.min(limit));
    let sweep = breadth_first_sweep(&adjacent);
    let sweep_width = induced_width(domains, adjacent, &sweep, bound, stop)?;
    match greedy {
        Some((width, order)) if width <= sweep_width => Ok(order),
        _ if sweep_width <= limit => Ok(sweep),
        _ => Err(OrderStop::TooWide(sweep_width)),
    }
}

/// Why no order: one needs a table of this many entries (log2), or `stop` said so (the
/// deadline or the interrupt flag; a large program's min-fill takes long, so it is asked
/// every [`STOP_PERIOD`] variables).
#[derive(Debug)]
pub(super) enum OrderStop {
    TooWide(f64),
    Stopped,
}

/// Variables placed between two questions to `stop`.
const STOP_PERIOD: usize = 1024;

/// Each variable's neighbours: the variables it shares a factor with.
fn interaction_graph(n: usize, factors: &[Factor]) -> Vec<FxHashSet<u32>> {
    let mut adjacent: Vec<FxHashSet<u32>> = vec![FxHashSet::default(); n];
    for f in factors {
        for &a in &f.scope {
            for &b in &f.scope {
                if a != b {
                    adjacent[a.0 as usize].insert(b.0);
                }
            }
        }
    }
    adjacent
}

/// log2 of the largest table `order` builds (the eliminated variable with its neighbours at
/// that point), stopping early at anything over `stop`.
fn induced_width(
    domains: &[u32],
    mut adjacent: Vec<FxHashSet<u32>>,
    order: &[VarId],
    bound: f64,
    stop: &dyn Fn() -> bool,
) -> Result<f64, OrderStop> {
    let bits = |v: u32| f64::from(domains[v as usize]).log2();
    let mut widest: f64 = 0.0;
    for (i, v) in order.iter().enumerate() {
        if i % STOP_PERIOD == STOP_PERIOD - 1 && stop() {
            return Err(OrderStop::Stopped);
        }
        let nbrs = eliminate_vertex(&mut adjacent, v.0);
        widest = widest.max(bits(v.0) + nbrs.iter().map(|&u| bits(u)).sum::<f64>());
        if widest > bound {
            return Ok(widest);
        }
    }
    Ok(widest)
}

/// Removes `v` from the graph, its neighbours joined to one another (the clique its table
/// spans); the neighbours.
fn eliminate_vertex(adjacent: &mut [FxHashSet<u32>], v: u32) -> Vec<u32> {
    let nbrs: Vec<u32> = adjacent[v as usize].drain().collect();
    for &a in &nbrs {
        adjacent[a as usize].remove(&v);
        for &b in &nbrs {
            if a != b {
                adjacent[a as usize].insert(b);
            }
        }
    }
    nbrs
}

/// The variables in breadth-first order from a peripheral one (the last reached of a search
/// from the last reached of a first search), each connected part in turn, eliminated from
/// the far end back: the order of the layers, as a sweep across the graph.
fn breadth_first_sweep(adjacent: &[FxHashSet<u32>]) -> Vec<VarId> {
    let n = adjacent.len();
    let mut placed = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let bfs = |start: u32, seen: &mut Vec<bool>| -> Vec<u32> {
        let mut queue = std::collections::VecDeque::from([start]);
        seen[start as usize] = true;
        let mut out = Vec::new();
        while let Some(v) = queue.pop_front() {
            out.push(v);
            let mut next: Vec<u32> = adjacent[v as usize]
                .iter()
                .copied()
                .filter(|&u| !seen[u as usize])
                .collect();
            next.sort_unstable();
            for u in next {
                seen[u as usize] = true;
                queue.push_back(u);
            }
        }
        out
    };
    for start in 0..n as u32 {
        if placed[start as usize] {
            continue;
        }
        let mut seen = placed.clone();
        let first = bfs(start, &mut seen);
        let far = *first.last().expect("the start itself");
        let mut seen = placed.clone();
        let layers = bfs(far, &mut seen);
        for &v in layers.iter().rev() {
            placed[v as usize] = true;
            order.push(VarId(v));
        }
    }
    order
}

/// The greedy min-fill order with log2 of its widest table, or `Err(log2 entries)` once a
/// table would exceed `limit`. A variable's score is current when it is taken (every change
/// to its neighbourhood rescored it), so the widths taken are the order's own.
fn greedy_min_fill(
    domains: &[u32],
    mut adjacent: Vec<FxHashSet<u32>>,
    limit: f64,
    stop: &dyn Fn() -> bool,
) -> Result<(f64, Vec<VarId>), OrderStop> {
    let n = domains.len();
    let bits = |v: u32| f64::from(domains[v as usize]).log2();
    let score = |adjacent: &[FxHashSet<u32>], v: u32| -> (usize, u64) {
        let nbrs = &adjacent[v as usize];
        let width: f64 = bits(v) + nbrs.iter().map(|&u| bits(u)).sum::<f64>();
        let fill = if nbrs.len() > EXACT_DEGREE {
            nbrs.len() * nbrs.len()
        } else {
            let list: Vec<u32> = nbrs.iter().copied().collect();
            let mut missing = 0;
            for (i, &a) in list.iter().enumerate() {
                for &b in &list[i + 1..] {
                    if !adjacent[a as usize].contains(&b) {
                        missing += 1;
                    }
                }
            }
            missing
        };
        (fill, (width * 1024.0) as u64)
    };
    let mut version = vec![0u32; n];
    let mut heap: BinaryHeap<Reverse<(usize, u64, u32, u32)>> = (0..n as u32)
        .map(|v| {
            let (fill, width) = score(&adjacent, v);
            Reverse((fill, width, v, 0))
        })
        .collect();
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut widest: f64 = 0.0;
    while let Some(Reverse((_, width, v, stamp))) = heap.pop() {
        if done[v as usize] || stamp != version[v as usize] {
            continue;
        }
        let log2 = width as f64 / 1024.0;
        if log2 > limit {
            return Err(OrderStop::TooWide(log2));
        }
        if order.len() % STOP_PERIOD == STOP_PERIOD - 1 && stop() {
            return Err(OrderStop::Stopped);
        }
        widest = widest.max(log2);
        done[v as usize] = true;
        order.push(VarId(v));
        let nbrs = eliminate_vertex(&mut adjacent, v);
        // The new edges change the scores of the neighbours and of their neighbours.
        let mut touched: Vec<u32> = nbrs.clone();
        for &a in &nbrs {
            if adjacent[a as usize].len() <= EXACT_DEGREE {
                touched.extend(adjacent[a as usize].iter().copied());
            }
        }
        touched.sort_unstable();
        touched.dedup();
        for a in touched {
            version[a as usize] += 1;
            let (fill, width) = score(&adjacent, a);
            heap.push(Reverse((fill, width, a, version[a as usize])));
        }
    }
    Ok((widest, order))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The moral graph of an n×n grid network (each node with its upper and left parents)
    /// has treewidth about n; min-fill must find an order close to it.
    #[test]
    fn the_order_is_narrow_on_a_grid() {
        let n = 14u32;
        let id = |i: u32, j: u32| VarId(i * n + j);
        let domains = vec![2; (n * n) as usize];
        let mut factors = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let mut scope = vec![id(i, j)];
                if i > 0 {
                    scope.push(id(i - 1, j));
                }
                if j > 0 {
                    scope.push(id(i, j - 1));
                }
                scope.sort_unstable();
                let size = 1 << scope.len();
                factors.push(Factor::new(scope, &domains, vec![1.0; size]));
            }
        }
        let order = elimination_order(&domains, &factors, 1 << 30, &|| false).expect("an order");
        assert_eq!(order.len(), (n * n) as usize);
        let width = induced_width(
            &domains,
            interaction_graph(domains.len(), &factors),
            &order,
            99.0,
            &|| false,
        )
        .expect("never stopped");
        assert!(width <= f64::from(n + 3), "width {width}");
    }
}
