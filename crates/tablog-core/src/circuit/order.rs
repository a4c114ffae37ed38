//! Variable orders: ground program → choice nodes in level order.
//!
//! Every order lists each choice group's materialised heads consecutively (in head order), so
//! the sequential AD encoding stays local. [`depth_first`] and [`breadth_first`] are walks from
//! the targets; [`force`] refines a walk by placing every choice at the centre of gravity of the
//! rules it occurs in (the FORCE heuristic of Aloul, Markov and Sakallah, 2003); [`refined`]
//! picks the better refined walk.

/// FORCE from both walks; the breadth-first start only when its total span is clearly (10%)
/// smaller. Measured: breadth-first wins on rings with chords (`reach_160`: span 15k against
/// 208k, 4k BDD nodes against a blow-up), depth-first on social networks and grids, where the
/// spans are close (`smokers_20`: 1157 against 1148, yet 23k against 150k BDD nodes).
pub fn refined(gp: &GroundProgram) -> Vec<NodeId> {
    let (depth, depth_span) = force(gp, &depth_first(gp));
    let (breadth, breadth_span) = force(gp, &breadth_first(gp));
    if breadth_span < 0.9 * depth_span {
        breadth
    } else {
        depth
    }
}

use crate::ground::ground_program::{GroundProgram, Lit, NodeId, NodeKind};

/// The materialised heads of a choice group, in head order (their levels are consecutive).
pub fn sorted_members(gp: &GroundProgram, group: u32) -> Vec<(u32, NodeId)> {
    let mut members = gp.groups[group as usize].members.clone();
    members.sort();
    members
}

/// Choice nodes in first-reached order of a breadth-first walk over the ground program's
/// undirected node–literal graph, from the evidence and queries.
pub fn breadth_first(gp: &GroundProgram) -> Vec<NodeId> {
    let n = gp.nodes.len();
    // Only the relevant part has edges: a map, not a list per node (a deterministic closure
    // has ten million certain nodes, which a list each cost 240 MB).
    let mut adj: rustc_hash::FxHashMap<NodeId, Vec<NodeId>> = Default::default();
    for v in gp.relevant_nodes() {
        for &b in &gp.node(v).bodies {
            for l in gp.bodies[b as usize].iter() {
                adj.entry(v).or_default().push(l.node());
                adj.entry(l.node()).or_default().push(v);
            }
        }
    }
    let mut order = Vec::new();
    let mut seen = vec![false; n];
    let mut group_done = vec![false; gp.groups.len()];
    let roots: Vec<NodeId> = gp.targets().filter_map(|t| t.lit.map(Lit::node)).collect();
    let mut queue = std::collections::VecDeque::new();
    for r in roots {
        if std::mem::replace(&mut seen[r.0 as usize], true) {
            continue;
        }
        queue.push_back(r);
        while let Some(v) = queue.pop_front() {
            if let NodeKind::Choice { group, .. } = gp.node(v).kind {
                if !std::mem::replace(&mut group_done[group as usize], true) {
                    order.extend(sorted_members(gp, group).into_iter().map(|(_, m)| m));
                }
            }
            for &w in adj.get(&v).map_or(&[][..], |a| &a[..]) {
                if !std::mem::replace(&mut seen[w.0 as usize], true) {
                    queue.push_back(w);
                }
            }
        }
    }
    order
}

/// Choice nodes in first-reached order of a depth-first walk from queries and evidence.
pub fn depth_first(gp: &GroundProgram) -> Vec<NodeId> {
    let mut order = Vec::new();
    let mut seen = vec![false; gp.nodes.len()];
    let mut group_done = vec![false; gp.groups.len()];
    // Evidence first: it is conjoined into every root, so its variables come first and each
    // query's own variables follow the part of the evidence they interact with.
    let roots: Vec<NodeId> = gp.targets().filter_map(|t| t.lit.map(Lit::node)).collect();
    // Iterative DFS visiting body literals in order.
    for root in roots {
        let mut stack: Vec<(NodeId, usize, usize)> = vec![(root, 0, 0)];
        if std::mem::replace(&mut seen[root.0 as usize], true) {
            continue;
        }
        while let Some(&mut (n, ref mut bi, ref mut li)) = stack.last_mut() {
            let node = gp.node(n);
            if let NodeKind::Choice { group, .. } = node.kind {
                if !std::mem::replace(&mut group_done[group as usize], true) {
                    order.extend(sorted_members(gp, group).into_iter().map(|(_, m)| m));
                }
                stack.pop();
                continue;
            }
            if *bi >= node.bodies.len() {
                stack.pop();
                continue;
            }
            let body = &gp.bodies[node.bodies[*bi] as usize];
            if *li >= body.len() {
                *bi += 1;
                *li = 0;
                continue;
            }
            let next = body[*li].node();
            *li += 1;
            if !std::mem::replace(&mut seen[next.0 as usize], true) {
                stack.push((next, 0, 0));
            }
        }
    }
    order
}

/// FORCE: starting from `initial` (choices in level order), every rule `head :- body` is a
/// hyperedge over its head and body nodes (a choice group counts as one vertex). Each round
/// moves every vertex to the mean centre of gravity of its hyperedges and re-ranks; the order
/// of the round with the smallest total hyperedge span is kept. Derived atoms start at the
/// mean position of the choices below them, so the walk's locality is the starting point.
pub fn force(gp: &GroundProgram, initial: &[NodeId]) -> (Vec<NodeId>, f64) {
    let relevant = gp.relevant_nodes();
    let graph = Hypergraph::new(gp, &relevant);
    let (pos, active) = graph.start(gp, &relevant, initial);
    let (best_span, pos) = graph.iterate(pos, &active);
    let groups = gp.groups.len();
    let mut chosen: Vec<usize> = Vec::new();
    let mut seen = vec![false; groups];
    for &c in initial {
        let g = graph.vertex(gp, c);
        if !std::mem::replace(&mut seen[g], true) {
            chosen.push(g);
        }
    }
    chosen.sort_by(|&a, &b| pos[a].total_cmp(&pos[b]));
    (
        chosen
            .into_iter()
            .flat_map(|g| sorted_members(gp, g as u32).into_iter().map(|(_, m)| m))
            .collect(),
        best_span,
    )
}

/// FORCE's hypergraph: vertices are the choice groups (`0..groups`), then the derived nodes
/// that rules of relevant nodes mention, numbered densely from `groups` (a deterministic
/// closure has ten million certain nodes, which per-node lists cost 240 MB for nothing); one
/// hyperedge per rule of a relevant node.
struct Hypergraph {
    groups: usize,
    vertices: usize,
    /// Each node's vertex (`groups + k`) plus one, 0 for a node no edge mentions (zeroed
    /// memory: untouched pages stay free).
    node_vertex: Vec<u32>,
    edges: Vec<Vec<usize>>,
    /// The hyperedges each vertex is in.
    incident: Vec<Vec<u32>>,
}

impl Hypergraph {
    fn new(gp: &GroundProgram, relevant: &[NodeId]) -> Hypergraph {
        let groups = gp.groups.len();
        let mut graph = Hypergraph {
            groups,
            vertices: groups,
            node_vertex: vec![0; gp.nodes.len()],
            edges: Vec::new(),
            incident: Vec::new(),
        };
        // Every relevant node gets a vertex (the bodies of relevant nodes are relevant too).
        for &v in relevant {
            graph.add_vertex(gp, v);
        }
        for &v in relevant {
            for &b in &gp.node(v).bodies {
                let mut e: Vec<usize> = std::iter::once(graph.add_vertex(gp, v))
                    .chain(
                        gp.bodies[b as usize]
                            .iter()
                            .map(|l| graph.add_vertex(gp, l.node()))
                            .collect::<Vec<_>>(),
                    )
                    .collect();
                e.sort_unstable();
                e.dedup();
                if e.len() > 1 {
                    graph.edges.push(e);
                }
            }
        }
        graph.incident = vec![Vec::new(); graph.vertices];
        for (i, e) in graph.edges.iter().enumerate() {
            for &x in e {
                graph.incident[x].push(i as u32);
            }
        }
        graph
    }

    /// [`Hypergraph::vertex`], numbering a derived node met for the first time.
    fn add_vertex(&mut self, gp: &GroundProgram, m: NodeId) -> usize {
        if let NodeKind::Choice { group, .. } = gp.node(m).kind {
            return group as usize;
        }
        let slot = &mut self.node_vertex[m.0 as usize];
        if *slot == 0 {
            *slot = (self.vertices + 1) as u32;
            self.vertices += 1;
        }
        *slot as usize - 1
    }

    /// Vertex of a node: the group for a choice, the node's own vertex otherwise (every
    /// relevant node has one).
    fn vertex(&self, gp: &GroundProgram, m: NodeId) -> usize {
        match gp.node(m).kind {
            NodeKind::Choice { group, .. } => group as usize,
            _ => match self.node_vertex[m.0 as usize] {
                0 => self.vertices,
                k => k as usize - 1,
            },
        }
    }

    /// The starting positions, ranked, and the vertices that take part. Choices start at
    /// their rank in `initial`; derived atoms at the mean of their choices, bottom-up
    /// (repeated so that atoms above atoms get positions too; cycles keep the default).
    fn start(
        &self,
        gp: &GroundProgram,
        relevant: &[NodeId],
        initial: &[NodeId],
    ) -> (Vec<f64>, Vec<usize>) {
        let mut pos = vec![f64::NAN; self.vertices];
        for (rank, &c) in initial.iter().enumerate() {
            let x = self.vertex(gp, c);
            if pos[x].is_nan() {
                pos[x] = rank as f64;
            }
        }
        for _ in 0..4 {
            for &v in relevant {
                let x = self.vertex(gp, v);
                if !pos[x].is_nan() {
                    continue;
                }
                let (mut sum, mut count) = (0.0, 0usize);
                for &b in &gp.node(v).bodies {
                    for l in gp.bodies[b as usize].iter() {
                        let p = pos[self.vertex(gp, l.node())];
                        if !p.is_nan() {
                            sum += p;
                            count += 1;
                        }
                    }
                }
                if count > 0 {
                    pos[x] = sum / count as f64;
                }
            }
        }
        let active: Vec<usize> = (0..self.vertices)
            .filter(|&x| !self.incident[x].is_empty() || (x < self.groups && !pos[x].is_nan()))
            .collect();
        for &x in &active {
            if pos[x].is_nan() {
                pos[x] = 0.0;
            }
        }
        rerank(&mut pos, &active);
        (pos, active)
    }

    /// The total span of the hyperedges at positions `pos`.
    fn span(&self, pos: &[f64]) -> f64 {
        self.edges
            .iter()
            .map(|e| {
                let (lo, hi) = e.iter().fold((f64::MAX, f64::MIN), |(lo, hi), &x| {
                    (lo.min(pos[x]), hi.max(pos[x]))
                });
                hi - lo
            })
            .sum()
    }

    /// Up to 64 rounds of moving every active vertex to the mean centre of gravity of its
    /// hyperedges; stops when a round does not shrink the span. The smallest span and its
    /// positions.
    fn iterate(&self, mut pos: Vec<f64>, active: &[usize]) -> (f64, Vec<f64>) {
        let mut best = (self.span(&pos), pos.clone());
        let mut cog = vec![0.0; self.edges.len()];
        for _ in 0..64 {
            for (i, e) in self.edges.iter().enumerate() {
                cog[i] = e.iter().map(|&x| pos[x]).sum::<f64>() / e.len() as f64;
            }
            for &x in active {
                if !self.incident[x].is_empty() {
                    pos[x] = self.incident[x]
                        .iter()
                        .map(|&i| cog[i as usize])
                        .sum::<f64>()
                        / self.incident[x].len() as f64;
                }
            }
            rerank(&mut pos, active);
            let s = self.span(&pos);
            if s < best.0 * 0.999 {
                best = (s, pos.clone());
            } else if s >= best.0 {
                break;
            }
        }
        best
    }
}

/// Replaces the active vertices' positions by their ranks.
fn rerank(pos: &mut [f64], active: &[usize]) {
    let mut sorted = active.to_vec();
    sorted.sort_by(|&a, &b| pos[a].total_cmp(&pos[b]));
    for (rank, &x) in sorted.iter().enumerate() {
        pos[x] = rank as f64;
    }
}
