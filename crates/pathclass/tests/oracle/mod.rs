//! Oracles computed from geometry alone, independent of the triangulation and the joint cover
//! (SPEC section 2, "what must hold"): random scenes, random collision-free paths, the
//! homotopy class of a loop from signed crossings of cut rays, and a grid search for where a
//! disc can go.
//!
//! **2D homotopy.** Every obstacle is convex, so it is star-shaped about an interior *anchor*
//! point `c_i`, and the free space (room minus obstacles) is homotopy equivalent to the room
//! minus the anchors. Cut the room along the vertical rays from each anchor straight up to the
//! top of the room: the rays have distinct `x`, so they are disjoint, and the room minus the
//! rays is simply connected. A loop's homotopy class in the free group on the anchors is the
//! freely reduced word of its signed ray crossings (the parts of a ray inside other obstacles
//! are never crossed, which changes nothing). Two paths with the same end points are homotopic
//! iff the loop "path 1, then path 2 reversed" has the empty reduced word.
//!
//! Nothing here uses `finer-jointcover` beyond writing the scene as `finer-scene/1` JSON.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::collections::VecDeque;

/// SplitMix64: a tiny seeded generator, so a proptest seed determines a whole scene.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x5851_f42d_4c95_7f2d)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[a, b)`.
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// True with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

pub type P2 = [f64; 2];
pub type P3 = [f64; 3];

fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: P2, b: P2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// Distance from `p` to segment `ab`.
pub fn point_segment(p: P2, a: P2, b: P2) -> f64 {
    let d = sub(b, a);
    let l2 = dot(d, d);
    let t = if l2 > 0.0 {
        (dot(sub(p, a), d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * d[0], a[1] + t * d[1]];
    dot(sub(p, q), sub(p, q)).sqrt()
}

/// Whether segments `ab` and `cd` properly or improperly intersect.
pub fn segments_intersect(a: P2, b: P2, c: P2, d: P2) -> bool {
    let d1 = cross(sub(b, a), sub(c, a));
    let d2 = cross(sub(b, a), sub(d, a));
    let d3 = cross(sub(d, c), sub(a, c));
    let d4 = cross(sub(d, c), sub(b, c));
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    point_segment(c, a, b) == 0.0
        || point_segment(d, a, b) == 0.0
        || point_segment(a, c, d) == 0.0
        || point_segment(b, c, d) == 0.0
}

/// Distance between segments `ab` and `cd`.
pub fn segment_segment(a: P2, b: P2, c: P2, d: P2) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment(a, c, d)
        .min(point_segment(b, c, d))
        .min(point_segment(c, a, b))
        .min(point_segment(d, a, b))
}

/// A convex polygon, counter-clockwise.
#[derive(Debug, Clone)]
pub struct Convex {
    /// Vertices, counter-clockwise.
    pub vertices: Vec<P2>,
    /// Whether to write it as a `box` (an axis-aligned rectangle) rather than a `polygon`.
    pub as_box: bool,
}

impl Convex {
    /// An axis-aligned box.
    pub fn rect(min: P2, max: P2) -> Self {
        Convex {
            vertices: vec![min, [max[0], min[1]], max, [min[0], max[1]]],
            as_box: true,
        }
    }

    /// Whether `p` is in the closed polygon.
    pub fn contains(&self, p: P2) -> bool {
        let n = self.vertices.len();
        (0..n).all(|i| {
            cross(
                sub(self.vertices[(i + 1) % n], self.vertices[i]),
                sub(p, self.vertices[i]),
            ) >= 0.0
        })
    }

    /// Distance from `p` to the polygon (0 inside).
    pub fn distance(&self, p: P2) -> f64 {
        if self.contains(p) {
            return 0.0;
        }
        let n = self.vertices.len();
        (0..n)
            .map(|i| point_segment(p, self.vertices[i], self.vertices[(i + 1) % n]))
            .fold(f64::INFINITY, f64::min)
    }

    /// Distance from segment `ab` to the polygon (0 when they meet).
    pub fn segment_distance(&self, a: P2, b: P2) -> f64 {
        if self.contains(a) || self.contains(b) {
            return 0.0;
        }
        let n = self.vertices.len();
        (0..n)
            .map(|i| segment_segment(a, b, self.vertices[i], self.vertices[(i + 1) % n]))
            .fold(f64::INFINITY, f64::min)
    }

    /// An interior point (the vertex average; inside because the polygon is convex).
    pub fn interior_point(&self) -> P2 {
        let n = self.vertices.len() as f64;
        let s = self
            .vertices
            .iter()
            .fold([0.0, 0.0], |s, v| [s[0] + v[0], s[1] + v[1]]);
        [s[0] / n, s[1] / n]
    }
}

/// A 2D scene of convex obstacles in a room `[0, w] × [0, h]`.
#[derive(Debug, Clone)]
pub struct Scene2 {
    /// The room's upper corner.
    pub size: P2,
    /// `"split"`, `"single"` or `"none"`.
    pub walls: &'static str,
    /// The obstacles.
    pub obstacles: Vec<Convex>,
}

fn num(x: f64) -> String {
    // Shortest round-trip representation: the crate reads exactly these numbers.
    format!("{x:?}")
}

impl Scene2 {
    /// The scene as `finer-scene/1` JSON, with `robot` (JSON text) and queries
    /// `(name, start, goal)`.
    pub fn to_json(&self, robot: &str, queries: &[(&str, Vec<f64>, Vec<f64>)]) -> String {
        let mut obstacles = Vec::new();
        for (i, o) in self.obstacles.iter().enumerate() {
            let shape = if o.as_box {
                let v = &o.vertices;
                format!(
                    "\"box\": {{\"min\": [{}, {}], \"max\": [{}, {}]}}",
                    num(v[0][0]),
                    num(v[0][1]),
                    num(v[2][0]),
                    num(v[2][1])
                )
            } else {
                let pts: Vec<String> = o
                    .vertices
                    .iter()
                    .map(|v| format!("[{}, {}]", num(v[0]), num(v[1])))
                    .collect();
                format!("\"polygon\": [{}]", pts.join(", "))
            };
            obstacles.push(format!("{{\"name\": \"o{i}\", {shape}}}"));
        }
        let qs: Vec<String> = queries
            .iter()
            .map(|(n, s, g)| {
                let f = |v: &Vec<f64>| v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ");
                format!(
                    "{{\"name\": \"{n}\", \"start\": [{}], \"goal\": [{}]}}",
                    f(s),
                    f(g)
                )
            })
            .collect();
        format!(
            "{{\"format\": \"finer-scene/1\", \"dim\": 2, \"bounds\": {{\"min\": [0, 0], \"max\": [{}, {}]}}, \"walls\": \"{}\", \"obstacles\": [{}], \"robot\": {robot}, \"queries\": [{}]}}",
            num(self.size[0]),
            num(self.size[1]),
            self.walls,
            obstacles.join(", "),
            qs.join(", ")
        )
    }

    /// Distance from `p` to the nearest obstacle or side of the room.
    pub fn clearance(&self, p: P2) -> f64 {
        let walls = p[0]
            .min(p[1])
            .min(self.size[0] - p[0])
            .min(self.size[1] - p[1]);
        self.obstacles
            .iter()
            .map(|o| o.distance(p))
            .fold(walls, f64::min)
    }

    /// Whether segment `ab` stays at least `margin` from every obstacle and side of the room.
    pub fn segment_clear(&self, a: P2, b: P2, margin: f64) -> bool {
        let inside = |p: P2| {
            p[0] >= margin
                && p[1] >= margin
                && p[0] <= self.size[0] - margin
                && p[1] <= self.size[1] - margin
        };
        inside(a)
            && inside(b)
            && self
                .obstacles
                .iter()
                .all(|o| o.segment_distance(a, b) >= margin)
    }

    /// Whether a polyline stays at least `margin` from everything.
    pub fn path_clear(&self, path: &[Vec<f64>], margin: f64) -> bool {
        path.windows(2)
            .all(|w| self.segment_clear([w[0][0], w[0][1]], [w[1][0], w[1][1]], margin))
    }

    /// Cut-ray anchors: one interior point per obstacle, with pairwise distinct `x`.
    pub fn anchors(&self) -> Vec<P2> {
        let mut a: Vec<P2> = self.obstacles.iter().map(Convex::interior_point).collect();
        // Obstacles never overlap, so equal x could only come from two obstacles one above the
        // other with the same centre line; nudge such anchors apart inside their obstacles.
        for i in 0..a.len() {
            for j in 0..i {
                if a[i][0] == a[j][0] {
                    let nudged = [a[i][0] + 1e-6, a[i][1]];
                    assert!(self.obstacles[i].contains(nudged));
                    a[i] = nudged;
                }
            }
        }
        a
    }
}

/// A free-group letter: anchor index and sign (`true` = crossing its ray left to right).
pub type Letter = (usize, bool);

/// Freely reduces a word.
pub fn reduce(word: &[Letter]) -> Vec<Letter> {
    let mut out: Vec<Letter> = Vec::with_capacity(word.len());
    for &x in word {
        if out.last() == Some(&(x.0, !x.1)) {
            out.pop();
        } else {
            out.push(x);
        }
    }
    out
}

/// The signed crossings of a polyline with the upward rays from `anchors`, in order along it
/// (not reduced). A vertex exactly on a ray's line is counted by the half-open rule
/// `x < x_i` versus `x >= x_i`, so crossings are never lost or doubled.
pub fn ray_crossings(anchors: &[P2], path: &[P2]) -> Vec<Letter> {
    let mut out = Vec::new();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mut hits: Vec<(f64, Letter)> = Vec::new();
        for (i, c) in anchors.iter().enumerate() {
            let (sa, sb) = (a[0] < c[0], b[0] < c[0]);
            if sa == sb {
                continue;
            }
            let t = (c[0] - a[0]) / (b[0] - a[0]);
            let y = a[1] + t * (b[1] - a[1]);
            if y > c[1] {
                hits.push((t, (i, sa)));
            }
        }
        hits.sort_by(|x, y| x.0.total_cmp(&y.0));
        out.extend(hits.into_iter().map(|h| h.1));
    }
    out
}

/// The reduced homotopy word of polyline `path` (any dimension ≥ 2; only `x`, `y` count).
pub fn path_word(anchors: &[P2], path: &[Vec<f64>]) -> Vec<Letter> {
    let pts: Vec<P2> = path.iter().map(|p| [p[0], p[1]]).collect();
    reduce(&ray_crossings(anchors, &pts))
}

/// Whether two paths with the same end points are homotopic (relative to the end points): the
/// loop `p1 · p2⁻¹` reduces to the empty word.
pub fn homotopic(anchors: &[P2], p1: &[Vec<f64>], p2: &[Vec<f64>]) -> bool {
    let mut w = path_word(anchors, p1);
    let back: Vec<Letter> = path_word(anchors, p2)
        .into_iter()
        .rev()
        .map(|(i, s)| (i, !s))
        .collect();
    w.extend(back);
    reduce(&w).is_empty()
}

/// A random convex polygon inside the box `[lo, hi]`: points on an ellipse at sorted random
/// angles, or (sometimes) the box itself shrunk at random.
pub fn random_convex(rng: &mut Rng, lo: P2, hi: P2) -> Convex {
    let c = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
    let r = [0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1])];
    if rng.chance(0.4) {
        let w = [r[0] * rng.range(0.4, 1.0), r[1] * rng.range(0.4, 1.0)];
        let off = [
            rng.range(-1.0, 1.0) * (r[0] - w[0]),
            rng.range(-1.0, 1.0) * (r[1] - w[1]),
        ];
        return Convex::rect(
            [c[0] + off[0] - w[0], c[1] + off[1] - w[1]],
            [c[0] + off[0] + w[0], c[1] + off[1] + w[1]],
        );
    }
    let n = 3 + rng.below(5);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| rng.range(0.0, std::f64::consts::TAU))
        .collect();
    angles.sort_by(f64::total_cmp);
    // Keep angles apart so the polygon is not a sliver (and stays strictly convex).
    angles.dedup_by(|a, b| (*a - *b).abs() < 0.3);
    if angles.len() < 3 || angles[angles.len() - 1] - angles[0] > std::f64::consts::TAU - 0.3 {
        angles = vec![0.3, 2.4, 4.3];
    }
    let s = [rng.range(0.5, 1.0), rng.range(0.5, 1.0)];
    Convex {
        vertices: angles
            .iter()
            .map(|a| [c[0] + r[0] * s[0] * a.cos(), c[1] + r[1] * s[1] * a.sin()])
            .collect(),
        as_box: false,
    }
}

/// A random room with convex obstacles in a jittered grid of cells, at least `gap` apart and
/// from the room's sides.
pub fn random_scene2(rng: &mut Rng, gap: f64) -> Scene2 {
    let size = [rng.range(8.0, 12.0), rng.range(6.0, 9.0)];
    let nx = 2 + rng.below(3);
    let ny = 1 + rng.below(3);
    let cw = size[0] / nx as f64;
    let ch = size[1] / ny as f64;
    let mut obstacles = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            if !rng.chance(0.8) {
                continue;
            }
            let lo = [i as f64 * cw + gap, j as f64 * ch + gap];
            let hi = [(i + 1) as f64 * cw - gap, (j + 1) as f64 * ch - gap];
            // A random sub-box of the cell, at least a third of it in each direction.
            let w = [
                (hi[0] - lo[0]) * rng.range(0.35, 1.0),
                (hi[1] - lo[1]) * rng.range(0.35, 1.0),
            ];
            let o = [
                lo[0] + rng.unit() * (hi[0] - lo[0] - w[0]),
                lo[1] + rng.unit() * (hi[1] - lo[1] - w[1]),
            ];
            obstacles.push(random_convex(rng, o, [o[0] + w[0], o[1] + w[1]]));
        }
    }
    if obstacles.is_empty() {
        obstacles.push(random_convex(
            rng,
            [0.4 * size[0], 0.4 * size[1]],
            [0.6 * size[0], 0.6 * size[1]],
        ));
    }
    let walls = ["split", "single", "none"][rng.below(3)];
    Scene2 {
        size,
        walls,
        obstacles,
    }
}

/// Free points of a square grid (random offset) and the grid edges between them (8-neighbours)
/// that stay `margin` away from everything: a roadmap for random paths and for deciding where
/// a disc of radius `margin` can go.
#[derive(Debug, Clone)]
pub struct FreeGrid {
    /// Node positions.
    pub nodes: Vec<P2>,
    /// Neighbours of each node.
    pub adjacent: Vec<Vec<usize>>,
    /// Connected component of each node.
    pub component: Vec<usize>,
}

impl FreeGrid {
    /// The grid of spacing `step` over `scene`.
    pub fn new(scene: &Scene2, step: f64, margin: f64, rng: &mut Rng) -> Self {
        let off = [rng.range(0.1, 0.9) * step, rng.range(0.1, 0.9) * step];
        let nx = ((scene.size[0] - off[0]) / step) as usize + 1;
        let ny = ((scene.size[1] - off[1]) / step) as usize + 1;
        let mut id = vec![usize::MAX; nx * ny];
        let mut nodes = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                let p = [off[0] + i as f64 * step, off[1] + j as f64 * step];
                if scene.clearance(p) >= margin {
                    id[i * ny + j] = nodes.len();
                    nodes.push(p);
                }
            }
        }
        let mut adjacent = vec![Vec::new(); nodes.len()];
        for i in 0..nx {
            for j in 0..ny {
                let a = id[i * ny + j];
                if a == usize::MAX {
                    continue;
                }
                for (di, dj) in [(1i64, 0i64), (0, 1), (1, 1), (1, -1)] {
                    let (ii, jj) = (i as i64 + di, j as i64 + dj);
                    if ii < 0 || jj < 0 || ii >= nx as i64 || jj >= ny as i64 {
                        continue;
                    }
                    let b = id[ii as usize * ny + jj as usize];
                    if b != usize::MAX && scene.segment_clear(nodes[a], nodes[b], margin) {
                        adjacent[a].push(b);
                        adjacent[b].push(a);
                    }
                }
            }
        }
        let mut component = vec![usize::MAX; nodes.len()];
        let mut next = 0;
        for s in 0..nodes.len() {
            if component[s] != usize::MAX {
                continue;
            }
            component[s] = next;
            let mut queue = VecDeque::from([s]);
            while let Some(a) = queue.pop_front() {
                for &b in &adjacent[a] {
                    if component[b] == usize::MAX {
                        component[b] = next;
                        queue.push_back(b);
                    }
                }
            }
            next += 1;
        }
        FreeGrid {
            nodes,
            adjacent,
            component,
        }
    }

    /// The largest component's nodes.
    pub fn largest_component(&self) -> Vec<usize> {
        let n = self.component.iter().copied().max().map_or(0, |m| m + 1);
        let mut size = vec![0usize; n];
        for &c in &self.component {
            size[c] += 1;
        }
        let Some(best) = (0..n).max_by_key(|&c| (size[c], usize::MAX - c)) else {
            return Vec::new();
        };
        (0..self.nodes.len())
            .filter(|&i| self.component[i] == best)
            .collect()
    }

    /// A shortest grid path from node `a` to node `b` (node indices, both included), with
    /// neighbours tried in a random order so equally short paths vary.
    pub fn route(&self, a: usize, b: usize, rng: &mut Rng) -> Option<Vec<usize>> {
        let mut prev = vec![usize::MAX; self.nodes.len()];
        prev[a] = a;
        let mut queue = VecDeque::from([a]);
        while let Some(x) = queue.pop_front() {
            if x == b {
                break;
            }
            let nb = &self.adjacent[x];
            let start = if nb.is_empty() {
                0
            } else {
                rng.below(nb.len())
            };
            for k in 0..nb.len() {
                let y = nb[(start + k) % nb.len()];
                if prev[y] == usize::MAX {
                    prev[y] = x;
                    queue.push_back(y);
                }
            }
        }
        if prev[b] == usize::MAX {
            return None;
        }
        let mut out = vec![b];
        while *out.last()? != a {
            out.push(prev[*out.last()?]);
        }
        out.reverse();
        Some(out)
    }

    /// A random route from node `a` to node `b` through up to `via` random intermediate nodes
    /// of the same component, as node indices.
    pub fn random_route(&self, a: usize, b: usize, via: usize, rng: &mut Rng) -> Vec<usize> {
        let comp: Vec<usize> = (0..self.nodes.len())
            .filter(|&i| self.component[i] == self.component[a])
            .collect();
        let mut stops = vec![a];
        for _ in 0..rng.below(via + 1) {
            stops.push(comp[rng.below(comp.len())]);
        }
        stops.push(b);
        let mut nodes = vec![a];
        for w in stops.windows(2) {
            let r = self.route(w[0], w[1], rng).expect("same component");
            nodes.extend_from_slice(&r[1..]);
        }
        nodes
    }

    /// The same route with a spur: at a random node it goes to a random node and comes back the
    /// same way (homotopic to the route, but a different polyline whose word must cancel).
    pub fn with_spur(&self, route: &[usize], rng: &mut Rng) -> Vec<usize> {
        let k = rng.below(route.len());
        let comp: Vec<usize> = (0..self.nodes.len())
            .filter(|&i| self.component[i] == self.component[route[k]])
            .collect();
        let m = comp[rng.below(comp.len())];
        let out_and_back = self.route(route[k], m, rng).expect("same component");
        let mut nodes = route[..=k].to_vec();
        nodes.extend_from_slice(&out_and_back[1..]);
        nodes.extend(out_and_back.iter().rev().skip(1));
        nodes.extend_from_slice(&route[k + 1..]);
        nodes
    }

    /// Waypoints of a route, dropping interior nodes where it goes straight on.
    pub fn waypoints(&self, nodes: &[usize]) -> Vec<Vec<f64>> {
        let mut pts: Vec<P2> = Vec::new();
        for &n in nodes {
            let p = self.nodes[n];
            if pts.last() == Some(&p) {
                continue;
            }
            if pts.len() >= 2 {
                let (u, v) = (pts[pts.len() - 2], pts[pts.len() - 1]);
                if cross(sub(v, u), sub(p, v)) == 0.0 && dot(sub(v, u), sub(p, v)) > 0.0 {
                    pts.pop();
                }
            }
            pts.push(p);
        }
        pts.into_iter().map(|p| p.to_vec()).collect()
    }
}

/// An axis-aligned 3D box.
#[derive(Debug, Clone, Copy)]
pub struct Box3 {
    /// Lower corner.
    pub min: P3,
    /// Upper corner.
    pub max: P3,
}

impl Box3 {
    /// Whether segment `ab` meets the box grown by `margin` (slab test; the grown box contains
    /// every point within `margin`, so "no" means the segment keeps `margin` away).
    pub fn segment_hits(&self, a: P3, b: P3, margin: f64) -> bool {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for k in 0..3 {
            let (lo, hi) = (self.min[k] - margin, self.max[k] + margin);
            let d = b[k] - a[k];
            if d == 0.0 {
                if a[k] < lo || a[k] > hi {
                    return false;
                }
            } else {
                let (mut u, mut v) = ((lo - a[k]) / d, (hi - a[k]) / d);
                if u > v {
                    std::mem::swap(&mut u, &mut v);
                }
                t0 = t0.max(u);
                t1 = t1.min(v);
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// A 3D room `[0, size]` with boxes, walls split.
#[derive(Debug, Clone)]
pub struct Scene3 {
    /// The room's upper corner.
    pub size: P3,
    /// The boxes.
    pub boxes: Vec<Box3>,
}

impl Scene3 {
    /// The scene as `finer-scene/1` JSON with a point robot.
    pub fn to_json(&self) -> String {
        let f = |p: &P3| format!("[{}, {}, {}]", num(p[0]), num(p[1]), num(p[2]));
        let obstacles: Vec<String> = self
            .boxes
            .iter()
            .enumerate()
            .map(|(i, b)| {
                format!(
                    "{{\"name\": \"b{i}\", \"box\": {{\"min\": {}, \"max\": {}}}}}",
                    f(&b.min),
                    f(&b.max)
                )
            })
            .collect();
        format!(
            "{{\"format\": \"finer-scene/1\", \"dim\": 3, \"bounds\": {{\"min\": [0, 0, 0], \"max\": {}}}, \"walls\": \"split\", \"obstacles\": [{}], \"robot\": {{\"kind\": \"point\"}}}}",
            f(&self.size),
            obstacles.join(", ")
        )
    }

    /// Whether a polyline stays `margin` away from every box and side.
    pub fn path_clear(&self, path: &[Vec<f64>], margin: f64) -> bool {
        let inside = |p: &[f64]| (0..3).all(|k| p[k] >= margin && p[k] <= self.size[k] - margin);
        path.iter().all(|p| inside(p))
            && path.windows(2).all(|w| {
                let a = [w[0][0], w[0][1], w[0][2]];
                let b = [w[1][0], w[1][1], w[1][2]];
                self.boxes.iter().all(|x| !x.segment_hits(a, b, margin))
            })
    }
}
