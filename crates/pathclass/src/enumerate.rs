//! Class enumeration: the `k` shortest paths in distinct classes between a start and a goal.
//!
//! The search runs on the *portal graph*: its nodes are the start, the goal and every passable
//! portal (placed at its centroid); two nodes are joined, through a region, when both lie on
//! that region's boundary (or inside it, for the start and goal), at the straight-line distance
//! between them. A path in this graph is a walk in `S_W` that never crosses a portal twice, so
//! distinct graph paths have distinct words, hence distinct classes. Yen's algorithm ("Finding
//! the k shortest loopless paths in a network", 1971) lists them in order of graph length.
//!
//! Each class is then *realised* as a point path inside its channel (the cells of its regions,
//! entered and left through its portals): a shortest chain of cells through the channel by
//! Dijkstra, then the funnel algorithm in 2D (the shortest path through the channel's edge
//! sequence, kept a little away from obstacle corners) and greedy string pulling in 3D, every
//! shortcut checked by tracing it. The realised path's word is checked to be the class's word.

use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};

use finer_jointcover::{Crossing, JointCover, PortalId, RegionId, WalkStep};

use crate::state::State;
use crate::word::PathWord;
use crate::{ClassError, Classifier, HomotopyKey};

/// Options for [`enumerate_classes`].
#[derive(Debug, Clone, PartialEq)]
pub struct EnumerateOptions {
    /// How many classes to return.
    pub k: usize,
    /// Keep only one class per homotopy class.
    pub distinct_homotopy: bool,
    /// The robot's clearance radius: portals narrower than twice this are impassable, and
    /// realised paths keep this far from portal ends where they can.
    pub radius: f64,
    /// Most candidate graph paths examined (bounds the work when `distinct_homotopy` filters
    /// many out).
    pub max_candidates: usize,
}

impl Default for EnumerateOptions {
    fn default() -> Self {
        EnumerateOptions {
            k: 5,
            distinct_homotopy: false,
            radius: 0.0,
            max_candidates: 200,
        }
    }
}

/// One enumerated class with a path realising it.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassPath {
    /// The class's word.
    pub word: PathWord,
    /// Its class key.
    pub class: String,
    /// Its homotopy class.
    pub homotopy: HomotopyKey,
    /// The homotopy key as a short string.
    pub homotopy_string: String,
    /// A point path in the class, start to goal.
    pub waypoints: Vec<Vec<f64>>,
    /// The realised path's length.
    pub length: f64,
}

/// A node of the portal graph: 0 is the start, 1 the goal, `2 + 2p + d` the crossing of portal
/// `p` forwards (`d = 0`, from its first region to its second) or backwards (`d = 1`).
type Node = usize;

#[derive(Debug, Clone, Copy)]
struct Edge {
    to: Node,
    cost: f64,
}

/// The portal graph, directed: an edge leads from the start or a crossing that ends in a region
/// to the goal or a crossing that starts in the same region.
struct PortalGraph {
    positions: Vec<[f64; 3]>,
    edges: Vec<Edge>,
    /// The node each edge leaves.
    source: Vec<Node>,
    /// For each node, the edges leaving it.
    outgoing: Vec<Vec<usize>>,
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn pad(p: &[f64]) -> [f64; 3] {
    [p[0], p[1], p.get(2).copied().unwrap_or(0.0)]
}

/// The crossing a node stands for.
fn crossing_of(node: Node) -> Option<Crossing> {
    (node >= 2).then(|| Crossing {
        portal: PortalId(((node - 2) / 2) as u32),
        forward: (node - 2).is_multiple_of(2),
    })
}

impl PortalGraph {
    fn new(
        cover: &JointCover,
        start: [f64; 3],
        goal: [f64; 3],
        rs: RegionId,
        rg: RegionId,
        passable: &[bool],
    ) -> Self {
        let mut positions = vec![start, goal];
        for p in &cover.portals {
            positions.push(p.centroid);
            positions.push(p.centroid);
        }
        let n = positions.len();
        let mut outgoing = vec![Vec::new(); n];
        let mut edges = Vec::new();
        let mut source = Vec::new();
        for r in &cover.regions {
            // Nodes arriving in r and nodes leaving r.
            let mut arrive = Vec::new();
            let mut leave = Vec::new();
            if r.id == rs {
                arrive.push(0);
            }
            if r.id == rg {
                leave.push(1);
            }
            for p in &r.portals {
                if !passable[p.0 as usize] {
                    continue;
                }
                let portal = &cover.portals[p.0 as usize];
                let forward = 2 + 2 * p.0 as usize;
                let backward = forward + 1;
                if portal.regions[1] == r.id {
                    arrive.push(forward);
                    leave.push(backward);
                } else {
                    arrive.push(backward);
                    leave.push(forward);
                }
            }
            for &u in &arrive {
                for &v in &leave {
                    // Crossing a portal and straight back is not a move.
                    if u >= 2 && v >= 2 && (u - 2) / 2 == (v - 2) / 2 {
                        continue;
                    }
                    outgoing[u].push(edges.len());
                    source.push(u);
                    edges.push(Edge {
                        to: v,
                        cost: dist(&positions[u], &positions[v]),
                    });
                }
            }
        }
        PortalGraph {
            positions,
            edges,
            source,
            outgoing,
        }
    }

    /// Dijkstra from `from` to the goal (node 1), avoiding `blocked_nodes` and `blocked_edges`.
    /// Returns the edge sequence.
    fn shortest(
        &self,
        from: Node,
        blocked_nodes: &HashSet<Node>,
        blocked_edges: &HashSet<usize>,
    ) -> Option<(f64, Vec<usize>)> {
        #[derive(PartialEq)]
        struct Item(f64, Node);
        impl Eq for Item {}
        impl PartialOrd for Item {
            fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Item {
            fn cmp(&self, o: &Self) -> Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let n = self.positions.len();
        let mut best = vec![f64::INFINITY; n];
        let mut via: Vec<Option<usize>> = vec![None; n];
        let mut heap = BinaryHeap::new();
        best[from] = 0.0;
        heap.push(Item(0.0, from));
        while let Some(Item(d, u)) = heap.pop() {
            if d > best[u] {
                continue;
            }
            if u == 1 {
                break;
            }
            for &e in &self.outgoing[u] {
                if blocked_edges.contains(&e) {
                    continue;
                }
                let v = self.edges[e].to;
                if blocked_nodes.contains(&v) {
                    continue;
                }
                let nd = d + self.edges[e].cost;
                if nd < best[v] {
                    best[v] = nd;
                    via[v] = Some(e);
                    heap.push(Item(nd, v));
                }
            }
        }
        if !best[1].is_finite() {
            return None;
        }
        let mut path = Vec::new();
        let mut u = 1;
        while u != from {
            let e = via[u]?;
            path.push(e);
            u = self.source[e];
        }
        path.reverse();
        Some((best[1], path))
    }

    fn nodes_of(&self, from: Node, path: &[usize]) -> Vec<Node> {
        let mut nodes = vec![from];
        nodes.extend(path.iter().map(|&e| self.edges[e].to));
        nodes
    }

    fn cost(&self, path: &[usize]) -> f64 {
        path.iter().map(|&e| self.edges[e].cost).sum()
    }

    /// Yen's k shortest loopless paths from the start to the goal, as edge sequences.
    fn yen(&self, limit: usize) -> Vec<Vec<usize>> {
        let none_n = HashSet::new();
        let none_e = HashSet::new();
        let Some((_, first)) = self.shortest(0, &none_n, &none_e) else {
            return Vec::new();
        };
        let mut found: Vec<Vec<usize>> = vec![first];
        let mut candidates: Vec<(f64, Vec<usize>)> = Vec::new();
        while found.len() < limit {
            let last = found[found.len() - 1].clone();
            let last_nodes = self.nodes_of(0, &last);
            for i in 0..last.len() {
                let spur = last_nodes[i];
                let root = &last[..i];
                let mut blocked_edges = HashSet::new();
                for p in &found {
                    if p.len() > i && p[..i] == *root {
                        blocked_edges.insert(p[i]);
                    }
                }
                let blocked_nodes: HashSet<Node> = last_nodes[..i].iter().copied().collect();
                if let Some((_, tail)) = self.shortest(spur, &blocked_nodes, &blocked_edges) {
                    let mut path = root.to_vec();
                    path.extend(tail);
                    if !found.contains(&path) && !candidates.iter().any(|(_, c)| *c == path) {
                        candidates.push((self.cost(&path), path));
                    }
                }
            }
            if candidates.is_empty() {
                break;
            }
            // The cheapest candidate (ties by edge ids, for determinism).
            let (best, _) = candidates
                .iter()
                .enumerate()
                .min_by(|(_, a), (_, b)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
                .map(|(i, c)| (i, c.0))
                .unwrap_or((0, 0.0));
            found.push(candidates.swap_remove(best).1);
        }
        found
    }
}

/// The word of a portal-graph path.
fn word_of(cover: &JointCover, graph: &PortalGraph, path: &[usize], rs: RegionId) -> PathWord {
    let state = |r: RegionId| State {
        root: r,
        chains: Vec::new(),
    };
    let mut word = PathWord::single(state(rs));
    for &e in path {
        if let Some(c) = crossing_of(graph.edges[e].to) {
            let p = &cover.portals[c.portal.0 as usize];
            let next = if c.forward {
                p.regions[1]
            } else {
                p.regions[0]
            };
            word.push(state(next), Some(c));
        }
    }
    word
}

/// Upper bound of the clearance inside a region: the largest circumradius of its cells (every
/// cell vertex lies on an obstacle, so no point of a cell is farther than that from one).
pub fn region_clearance(cover: &JointCover) -> Vec<f64> {
    let mesh = &cover.mesh;
    let mut out = vec![0.0f64; cover.regions.len()];
    for c in 0..mesh.cells.len() as u32 {
        let r = cover.region_of[c as usize];
        if r == finer_jointcover::mesh::NONE {
            continue;
        }
        let v = mesh.vertices(c);
        let all_owned = v.iter().all(|&x| !mesh.owners(x).is_empty());
        let radius = if all_owned {
            circumradius(
                &v.iter()
                    .map(|&x| mesh.points[x as usize])
                    .collect::<Vec<_>>(),
            )
        } else {
            f64::INFINITY
        };
        out[r as usize] = out[r as usize].max(radius);
    }
    out
}

/// Circumradius of a triangle (3 points) or tetrahedron (4 points); infinite when degenerate.
fn circumradius(p: &[[f64; 3]]) -> f64 {
    let sub = |a: &[f64; 3], b: &[f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross = |a: &[f64; 3], b: &[f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let r = if p.len() == 3 {
        let (a, b) = (sub(&p[1], &p[0]), sub(&p[2], &p[0]));
        let n = cross(&a, &b);
        let nn = dot(&n, &n);
        if nn == 0.0 {
            return f64::INFINITY;
        }
        // |a|²(b×n) + |b|²(n×a), over 2|n|².
        let t1 = cross(&b, &n).map(|x| x * dot(&a, &a));
        let t2 = cross(&n, &a).map(|x| x * dot(&b, &b));
        let c = [t1[0] + t2[0], t1[1] + t2[1], t1[2] + t2[2]].map(|x| x / (2.0 * nn));
        dot(&c, &c).sqrt()
    } else {
        let (a, b, c) = (sub(&p[1], &p[0]), sub(&p[2], &p[0]), sub(&p[3], &p[0]));
        let det = dot(&a, &cross(&b, &c));
        if det == 0.0 {
            return f64::INFINITY;
        }
        let t = [
            cross(&b, &c).map(|x| x * dot(&a, &a)),
            cross(&c, &a).map(|x| x * dot(&b, &b)),
            cross(&a, &b).map(|x| x * dot(&c, &c)),
        ];
        let o = [0, 1, 2].map(|k| (t[0][k] + t[1][k] + t[2][k]) / (2.0 * det));
        dot(&o, &o).sqrt()
    };
    if r.is_finite() { r } else { f64::INFINITY }
}

/// Which portals and regions a body of clearance radius `radius` can use (SPEC section 3): a
/// portal whose every Delaunay edge is shorter than `2 * radius` cannot be crossed, and a region
/// whose clearance bound is below `radius` cannot be entered.
pub fn passability(cover: &JointCover, radius: f64) -> (Vec<bool>, Vec<bool>) {
    let portals = cover
        .portals
        .iter()
        .map(|p| p.width >= 2.0 * radius)
        .collect();
    let clearance = region_clearance(cover);
    let regions = clearance.iter().map(|&c| c >= radius).collect();
    (portals, regions)
}

/// The `k` shortest paths in distinct classes from `start` to `goal` for a point or disc robot
/// (for other robots, the classes of the root key point's path).
///
/// # Errors
/// The start or goal is outside the workspace or inside an obstacle.
pub fn enumerate_classes(
    classifier: &Classifier<'_>,
    start: &[f64],
    goal: &[f64],
    options: &EnumerateOptions,
) -> Result<Vec<ClassPath>, ClassError> {
    let cover = classifier.cover();
    let locate = |p: &[f64], index: usize| -> Result<(u32, RegionId), ClassError> {
        let at = cover.locate(p, 0).map_err(|e| ClassError::Waypoint {
            index,
            problem: e.to_string(),
        })?;
        match (at.region, at.obstacle) {
            (Some(r), _) => Ok((at.cell, r)),
            (None, Some(o)) => Err(ClassError::in_obstacle(cover, o).at_waypoint(index)),
            (None, None) => Err(ClassError::Configuration("no region".into())),
        }
    };
    let (start_cell, rs) = locate(start, 0)?;
    let (goal_cell, rg) = locate(goal, 1)?;
    let (mut passable, regions_ok) = passability(cover, options.radius);
    for (p, ok) in cover.portals.iter().zip(passable.iter_mut()) {
        let usable = |r: RegionId| r == rs || r == rg || regions_ok[r.0 as usize];
        *ok = *ok && usable(p.regions[0]) && usable(p.regions[1]);
    }
    let graph = PortalGraph::new(cover, pad(start), pad(goal), rs, rg, &passable);
    // Graph lengths only approximate realised lengths, so look at more candidates than asked
    // for and keep the shortest realised ones.
    let limit = if options.distinct_homotopy {
        options.max_candidates.max(options.k)
    } else {
        (3 * options.k)
            .max(options.k + 5)
            .min(options.max_candidates.max(options.k))
    };
    let mut out: Vec<ClassPath> = Vec::new();
    let mut seen_homotopy = Vec::new();
    for path in graph.yen(limit) {
        let word = word_of(cover, &graph, &path, rs);
        if out.iter().any(|c| c.word == word) {
            continue;
        }
        let (homotopy, homotopy_string) = classifier.homotopy(&word);
        if options.distinct_homotopy && seen_homotopy.contains(&homotopy_string) {
            continue;
        }
        let channel = Channel::of(&word);
        let Some(waypoints) = realise(
            cover,
            &channel,
            start,
            goal,
            start_cell,
            goal_cell,
            options.radius,
        ) else {
            continue;
        };
        let length = waypoints
            .windows(2)
            .map(|w| dist(&pad(&w[0]), &pad(&w[1])))
            .sum();
        seen_homotopy.push(homotopy_string.clone());
        out.push(ClassPath {
            class: word.key_string(),
            word,
            homotopy,
            homotopy_string,
            waypoints,
            length,
        });
        if options.distinct_homotopy && out.len() >= options.k {
            break;
        }
    }
    out.sort_by(|a, b| a.length.total_cmp(&b.length).then(a.class.cmp(&b.class)));
    out.truncate(options.k);
    Ok(out)
}

/// A class's channel: its regions in order and the portal crossed between consecutive ones.
struct Channel {
    regions: Vec<RegionId>,
    crossings: Vec<Crossing>,
}

impl Channel {
    fn of(word: &PathWord) -> Self {
        Channel {
            regions: word.states.iter().map(|s| s.root).collect(),
            crossings: word
                .vias
                .iter()
                .map(|v| {
                    v.unwrap_or(Crossing {
                        portal: PortalId(u32::MAX),
                        forward: true,
                    })
                })
                .collect(),
        }
    }

    /// Whether a traced walk (regions and portals) is exactly the part of the channel from
    /// position `from` to `to`.
    fn matches(&self, steps: &[WalkStep], from: usize, to: usize) -> bool {
        let mut expected = Vec::with_capacity(2 * (to - from) + 1);
        expected.push(WalkStep::Region(self.regions[from]));
        for i in from..to {
            expected.push(WalkStep::Portal(self.crossings[i]));
            expected.push(WalkStep::Region(self.regions[i + 1]));
        }
        steps == expected.as_slice()
    }
}

/// Dijkstra over (cell, channel position) pairs: the cheapest chain of cells from the start's
/// cell to the goal's through the channel, moving within a region or across its next portal.
fn cell_chain(
    cover: &JointCover,
    channel: &Channel,
    start_cell: u32,
    goal_cell: u32,
) -> Option<Vec<(u32, usize)>> {
    use std::collections::HashMap;
    let mesh = &cover.mesh;
    let last = channel.regions.len() - 1;
    #[derive(PartialEq)]
    struct Item(f64, u32, usize);
    impl Eq for Item {}
    impl PartialOrd for Item {
        fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Item {
        fn cmp(&self, o: &Self) -> Ordering {
            o.0.total_cmp(&self.0)
                .then(o.1.cmp(&self.1))
                .then(o.2.cmp(&self.2))
        }
    }
    let mut best: HashMap<(u32, usize), f64> = HashMap::new();
    let mut prev: HashMap<(u32, usize), (u32, usize)> = HashMap::new();
    let mut heap = BinaryHeap::new();
    best.insert((start_cell, 0), 0.0);
    heap.push(Item(0.0, start_cell, 0));
    while let Some(Item(d, c, i)) = heap.pop() {
        if best.get(&(c, i)).is_some_and(|&b| d > b) {
            continue;
        }
        if c == goal_cell && i == last {
            let mut chain = vec![(c, i)];
            let mut cur = (c, i);
            while let Some(&p) = prev.get(&cur) {
                chain.push(p);
                cur = p;
            }
            chain.reverse();
            return Some(chain);
        }
        let gc = mesh.centroid(c);
        for k in 0..mesh.arity() {
            let nb = mesh.neighbors[c as usize][k];
            if nb == finer_jointcover::mesh::NONE {
                continue;
            }
            let rn = cover.region_of[nb as usize];
            let here = channel.regions[i].0;
            let next = if rn == here {
                Some(i)
            } else if i < last
                && rn == channel.regions[i + 1].0
                && cover.face_portal[c as usize][k] == channel.crossings[i].portal.0
            {
                Some(i + 1)
            } else {
                None
            };
            let Some(j) = next else {
                continue;
            };
            let nd = d + dist(&gc, &mesh.centroid(nb));
            if best.get(&(nb, j)).is_none_or(|&b| nd < b) {
                best.insert((nb, j), nd);
                prev.insert((nb, j), (c, i));
                heap.push(Item(nd, nb, j));
            }
        }
    }
    None
}

/// A point path in the channel from `start` to `goal`, checked by tracing.
fn realise(
    cover: &JointCover,
    channel: &Channel,
    start: &[f64],
    goal: &[f64],
    start_cell: u32,
    goal_cell: u32,
    radius: f64,
) -> Option<Vec<Vec<f64>>> {
    let chain = cell_chain(cover, channel, start_cell, goal_cell)?;
    let dim = cover.dim();
    let mesh = &cover.mesh;
    // Points: start, then for each step between cells the shared face's centroid (tagged with
    // the channel position after it), then the goal.
    let mut points: Vec<([f64; 3], usize)> = vec![(pad(start), 0)];
    let mut faces: Vec<([f64; 3], [f64; 3])> = Vec::new();
    for w in chain.windows(2) {
        let ((c, _), (nb, j)) = (w[0], w[1]);
        let k = (0..mesh.arity()).find(|&k| mesh.neighbors[c as usize][k] == nb)?;
        let (f, n) = mesh.face_array(c, k);
        let pts: Vec<[f64; 3]> = f[..n].iter().map(|&v| mesh.points[v as usize]).collect();
        let g = pts
            .iter()
            .fold([0.0; 3], |a, p| [a[0] + p[0], a[1] + p[1], a[2] + p[2]]);
        points.push((g.map(|x| x / n as f64), j));
        if dim == 2 {
            // Travelling from c into nb, edge k of c runs from its right end (vertex k + 1) to
            // its left end (vertex k + 2).
            let v = mesh.vertices(c);
            faces.push((
                mesh.points[v[(k + 1) % 3] as usize],
                mesh.points[v[(k + 2) % 3] as usize],
            ));
        }
    }
    points.push((pad(goal), channel.regions.len() - 1));
    let as_vec = |p: &[f64; 3]| p[..dim].to_vec();
    if dim == 2
        && let Some(path) = funnel(&pad(start), &pad(goal), &faces, radius)
    {
        let waypoints: Vec<Vec<f64>> = path.iter().map(as_vec).collect();
        if check(cover, channel, &waypoints) {
            return Some(waypoints);
        }
    }
    // String pulling: from each point, jump to the farthest point the straight segment reaches
    // while staying in the channel.
    let mut out = vec![points[0]];
    let mut i = 0;
    let mut steps = Vec::new();
    while i + 1 < points.len() {
        let mut j = points.len() - 1;
        while j > i + 1 {
            steps.clear();
            let ok = cover
                .trace_into(&as_vec(&points[i].0), &as_vec(&points[j].0), 0, &mut steps)
                .is_ok()
                && channel.matches(&steps, points[i].1, points[j].1);
            if ok {
                break;
            }
            j -= 1;
        }
        out.push(points[j]);
        i = j;
    }
    let waypoints: Vec<Vec<f64>> = out.iter().map(|p| as_vec(&p.0)).collect();
    check(cover, channel, &waypoints).then_some(waypoints)
}

/// Whether a polyline's traced walk is exactly the channel.
fn check(cover: &JointCover, channel: &Channel, waypoints: &[Vec<f64>]) -> bool {
    let mut steps = Vec::new();
    let mut hint = 0;
    for w in waypoints.windows(2) {
        match cover.trace_into(&w[0], &w[1], hint, &mut steps) {
            Ok(end) => hint = end.cell,
            Err(_) => return false,
        }
    }
    channel.matches(&steps, 0, channel.regions.len() - 1)
}

/// The funnel algorithm: the shortest path from `start` to `goal` through the sequence of
/// portal edges `(right, left)`, each shrunk at both ends by `margin` (capped at 45% of its
/// length) so the path keeps off obstacle corners.
fn funnel(
    start: &[f64; 3],
    goal: &[f64; 3],
    edges: &[([f64; 3], [f64; 3])],
    radius: f64,
) -> Option<Vec<[f64; 3]>> {
    let cross = |o: &[f64; 3], a: &[f64; 3], b: &[f64; 3]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut portals: Vec<([f64; 3], [f64; 3])> = Vec::with_capacity(edges.len() + 2);
    portals.push((*start, *start));
    for (r, l) in edges {
        let len = dist(r, l);
        if len == 0.0 {
            return None;
        }
        let margin = radius.max(0.02 * len).min(0.45 * len);
        let t = margin / len;
        let shrink =
            |a: &[f64; 3], b: &[f64; 3]| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), 0.0];
        portals.push((shrink(r, l), shrink(l, r)));
    }
    portals.push((*goal, *goal));
    // Mononen's "simple stupid funnel".
    let mut path = vec![*start];
    let (mut apex, mut left, mut right) = (*start, portals[0].1, portals[0].0);
    let (mut left_i, mut right_i) = (0usize, 0usize);
    let mut apex_i;
    let mut i = 1;
    let mut guard = 0usize;
    while i < portals.len() {
        guard += 1;
        if guard > 8 * portals.len() + 16 {
            return None;
        }
        let (r, l) = portals[i];
        // Tighten the right side.
        if cross(&apex, &right, &r) >= 0.0 {
            if apex == right || cross(&apex, &left, &r) < 0.0 {
                right = r;
                right_i = i;
            } else {
                path.push(left);
                apex = left;
                apex_i = left_i;
                left = apex;
                right = apex;
                left_i = apex_i;
                right_i = apex_i;
                i = apex_i + 1;
                continue;
            }
        }
        // Tighten the left side.
        if cross(&apex, &left, &l) <= 0.0 {
            if apex == left || cross(&apex, &right, &l) > 0.0 {
                left = l;
                left_i = i;
            } else {
                path.push(right);
                apex = right;
                apex_i = right_i;
                left = apex;
                right = apex;
                left_i = apex_i;
                right_i = apex_i;
                i = apex_i + 1;
                continue;
            }
        }
        i += 1;
    }
    if path.last() != Some(goal) {
        path.push(*goal);
    }
    Some(path)
}
