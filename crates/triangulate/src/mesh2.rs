//! The mutable 2D triangle mesh behind [`crate::Triangulation2`]: triangles with vertex and
//! neighbour triples, closed into a topological sphere by *ghost* triangles that share a vertex at
//! infinity, and updated by Bowyer–Watson insertion.
//!
//! ```text
//!            v2                 Triangle t = [v0, v1, v2], counter-clockwise.
//!           /  \                Edge k is the edge opposite vertex k:
//!      e1  /    \  e0             e0 = (v1, v2), e1 = (v2, v0), e2 = (v0, v1),
//!         /  t   \              and neighbours[t][k] is the triangle across edge k.
//!       v0 ------ v1
//!            e2
//! ```
//!
//! A ghost triangle `[a, b, GHOST]` sits on hull edge `a → b` with the interior on its right, so
//! a point `p` is beyond that hull edge when `orient2d(a, b, p) > 0`. The ghost vertex is always
//! stored in position 2. Slots of deleted triangles are recycled through a free list, so triangle
//! ids stay valid until the triangle is destroyed.

use crate::predicates::{incircle_sos, orient2d};

/// The vertex at infinity shared by all ghost triangles.
pub(crate) const GHOST: u32 = u32::MAX;
/// No triangle / no vertex.
pub(crate) const NONE: u32 = u32::MAX;
/// Marks the vertex triple of a deleted triangle slot.
const DEAD: u32 = u32::MAX - 1;

/// Where a walk from a hint ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Walk {
    /// `p` is inside or on the boundary of finite triangle `t`.
    Inside(u32),
    /// `p` is strictly beyond the hull edge of ghost triangle `t`.
    Outside(u32),
}

/// Result of inserting a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Inserted {
    /// The point became a vertex.
    New,
    /// The point coincides with an existing vertex, which is returned.
    Duplicate(u32),
}

/// Mutable triangle mesh with ghost triangles (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct Mesh2 {
    /// All points; vertex ids are indices into this.
    pub(crate) pts: Vec<[f64; 2]>,
    /// Vertex triples, counter-clockwise; `[DEAD; 3]` for free slots.
    pub(crate) tv: Vec<[u32; 3]>,
    /// Neighbour triples, `tn[t][k]` across edge `k`.
    pub(crate) tn: Vec<[u32; 3]>,
    /// Constrained-edge bits: bit `k` set when edge `k` of the triangle is constrained.
    pub(crate) tc: Vec<u8>,
    /// For each point, one live triangle incident to it, or `NONE` if it is not a vertex.
    pub(crate) vt: Vec<u32>,
    free: Vec<u32>,
    /// Number of live triangles, ghosts included.
    live: usize,
    /// Start of the next walk.
    last: u32,
    rng: u32,
    // Scratch, kept to avoid allocation per insertion.
    mark: Vec<u32>,
    generation: u32,
    stack: Vec<u32>,
    cavity: Vec<u32>,
    boundary: Vec<Boundary>,
    link: Vec<u32>,
    link_ghost: u32,
}

#[derive(Debug, Clone, Copy)]
struct Boundary {
    /// Edge start and end, counter-clockwise as seen from inside the cavity.
    u: u32,
    w: u32,
    /// The triangle outside the cavity across the edge.
    outside: u32,
    /// Whether the edge is constrained.
    constrained: bool,
    /// The new triangle built on this edge.
    new: u32,
}

#[inline(always)]
pub(crate) fn next(k: usize) -> usize {
    if k == 2 { 0 } else { k + 1 }
}

#[inline(always)]
pub(crate) fn prev(k: usize) -> usize {
    if k == 0 { 2 } else { k - 1 }
}

/// Whether `p`, collinear with `a` and `b`, lies strictly between them.
#[inline]
pub(crate) fn strictly_between(a: &[f64; 2], b: &[f64; 2], p: &[f64; 2]) -> bool {
    if a[0] != b[0] {
        (a[0] < p[0] && p[0] < b[0]) || (b[0] < p[0] && p[0] < a[0])
    } else {
        (a[1] < p[1] && p[1] < b[1]) || (b[1] < p[1] && p[1] < a[1])
    }
}

impl Mesh2 {
    /// A mesh of one counter-clockwise triangle `a, b, c` of `pts` and its three ghosts.
    pub(crate) fn new(pts: Vec<[f64; 2]>, a: u32, b: u32, c: u32) -> Self {
        debug_assert!(orient2d(&pts[a as usize], &pts[b as usize], &pts[c as usize]) > 0.0);
        let n = pts.len();
        let mut m = Mesh2 {
            pts,
            tv: Vec::with_capacity(2 * n + 8),
            tn: Vec::with_capacity(2 * n + 8),
            tc: Vec::with_capacity(2 * n + 8),
            vt: vec![NONE; n],
            free: Vec::new(),
            live: 0,
            last: 0,
            rng: 0x9e37_79b9,
            mark: Vec::new(),
            generation: 0,
            stack: Vec::new(),
            cavity: Vec::new(),
            boundary: Vec::new(),
            link: vec![NONE; n],
            link_ghost: NONE,
        };
        // t0 = [a, b, c]; ghosts on the reversed edges: g0 on (c, b), g1 on (a, c), g2 on (b, a).
        let t0 = m.alloc([a, b, c]);
        let g0 = m.alloc([c, b, GHOST]);
        let g1 = m.alloc([a, c, GHOST]);
        let g2 = m.alloc([b, a, GHOST]);
        m.tn[t0 as usize] = [g0, g1, g2];
        // Ghost [x, y, G]: edge 2 = (x, y) is the hull edge; edge 0 = (y, G); edge 1 = (G, x).
        m.tn[g0 as usize] = [g2, g1, t0]; // (b,G) shared with g2=[b,a,G]'s edge 1 (G,b)
        m.tn[g1 as usize] = [g0, g2, t0];
        m.tn[g2 as usize] = [g1, g0, t0];
        m.vt[a as usize] = t0;
        m.vt[b as usize] = t0;
        m.vt[c as usize] = t0;
        m.last = t0;
        m
    }

    fn alloc(&mut self, v: [u32; 3]) -> u32 {
        self.live += 1;
        if let Some(t) = self.free.pop() {
            self.tv[t as usize] = v;
            self.tn[t as usize] = [NONE; 3];
            self.tc[t as usize] = 0;
            t
        } else {
            self.tv.push(v);
            self.tn.push([NONE; 3]);
            self.tc.push(0);
            (self.tv.len() - 1) as u32
        }
    }

    fn release(&mut self, t: u32) {
        self.tv[t as usize] = [DEAD; 3];
        self.live -= 1;
        self.free.push(t);
    }

    /// Whether slot `t` holds a live triangle.
    #[inline]
    pub(crate) fn is_alive(&self, t: u32) -> bool {
        self.tv[t as usize][0] != DEAD
    }

    /// Whether live triangle `t` is a ghost.
    #[inline]
    pub(crate) fn is_ghost(&self, t: u32) -> bool {
        self.tv[t as usize][2] == GHOST
    }

    /// Number of live finite triangles.
    pub(crate) fn finite_count(&self) -> usize {
        self.live - self.ghost_count()
    }

    fn ghost_count(&self) -> usize {
        (0..self.tv.len() as u32)
            .filter(|&t| self.is_alive(t) && self.is_ghost(t))
            .count()
    }

    /// Position of vertex `v` in triangle `t`.
    #[inline]
    pub(crate) fn index_of(&self, t: u32, v: u32) -> usize {
        let tv = &self.tv[t as usize];
        if tv[0] == v {
            0
        } else if tv[1] == v {
            1
        } else {
            debug_assert_eq!(tv[2], v);
            2
        }
    }

    /// Position of neighbour `nb` among the neighbours of `t`.
    #[inline]
    pub(crate) fn neighbor_index(&self, t: u32, nb: u32) -> usize {
        let tn = &self.tn[t as usize];
        if tn[0] == nb {
            0
        } else if tn[1] == nb {
            1
        } else {
            debug_assert_eq!(tn[2], nb);
            2
        }
    }

    #[inline]
    pub(crate) fn point(&self, v: u32) -> &[f64; 2] {
        &self.pts[v as usize]
    }

    #[inline]
    fn random3(&mut self) -> usize {
        // xorshift32
        let mut x = self.rng;
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        self.rng = x;
        (x % 3) as usize
    }

    /// A live triangle to start a walk from, near `hint` if it is live.
    fn start(&self, hint: u32) -> u32 {
        if (hint as usize) < self.tv.len() && self.is_alive(hint) {
            return hint;
        }
        if (self.last as usize) < self.tv.len() && self.is_alive(self.last) {
            return self.last;
        }
        (0..self.tv.len() as u32)
            .find(|&t| self.is_alive(t))
            .unwrap_or(0)
    }

    /// Remembering stochastic walk (Devillers, Pion and Teillaud, "Walking in a triangulation",
    /// 2002) from `hint` towards `p`. Terminates on any triangulation, constrained or not.
    pub(crate) fn walk(&mut self, p: &[f64; 2], hint: u32) -> Walk {
        let mut t = self.start(hint);
        if self.is_ghost(t) {
            t = self.tn[t as usize][2];
        }
        let mut came_from = NONE;
        loop {
            let v = self.tv[t as usize];
            let r = self.random3();
            let mut moved = false;
            for i in 0..3 {
                let k = (r + i) % 3;
                let nb = self.tn[t as usize][k];
                if nb == came_from {
                    continue;
                }
                let a = &self.pts[v[next(k)] as usize];
                let b = &self.pts[v[prev(k)] as usize];
                if orient2d(a, b, p) < 0.0 {
                    if self.is_ghost(nb) {
                        return Walk::Outside(nb);
                    }
                    came_from = t;
                    t = nb;
                    moved = true;
                    break;
                }
            }
            if !moved {
                // The edge we came through need not be re-tested: p is on its far side or on it.
                return Walk::Inside(t);
            }
        }
    }

    /// Whether point `p` is in conflict with live triangle `t`: inside its (perturbed)
    /// circumcircle, or, for a ghost, strictly beyond its hull edge or strictly inside it.
    #[inline]
    pub(crate) fn in_conflict(&self, t: u32, p: &[f64; 2]) -> bool {
        let v = self.tv[t as usize];
        let a = &self.pts[v[0] as usize];
        let b = &self.pts[v[1] as usize];
        if v[2] == GHOST {
            let o = orient2d(a, b, p);
            o > 0.0 || (o == 0.0 && strictly_between(a, b, p))
        } else {
            incircle_sos(a, b, &self.pts[v[2] as usize], p) > 0
        }
    }

    fn next_generation(&mut self) -> u32 {
        if self.mark.len() < self.tv.len() {
            self.mark.resize(self.tv.len() + self.tv.len() / 2 + 16, 0);
        }
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.mark.iter_mut().for_each(|m| *m = 0);
            self.generation = 1;
        }
        self.generation
    }

    /// Inserts point `i` (an index into `pts`) by Bowyer–Watson. Constrained edges bound the
    /// cavity, except a constrained edge that the point lies on, which is split in two
    /// constrained halves.
    pub(crate) fn insert(&mut self, i: u32) -> Inserted {
        let p = self.pts[i as usize];
        let seed = match self.walk(&p, self.last) {
            Walk::Inside(t) => {
                for &v in &self.tv[t as usize] {
                    if self.pts[v as usize] == p {
                        return Inserted::Duplicate(v);
                    }
                }
                t
            }
            Walk::Outside(t) => t,
        };
        self.insert_from_seed(i, seed);
        Inserted::New
    }

    /// Bowyer–Watson insertion of point `i`, whose conflict region contains triangle `seed`.
    pub(crate) fn insert_from_seed(&mut self, i: u32, seed: u32) {
        let p = self.pts[i as usize];
        let g = self.next_generation();
        self.cavity.clear();
        self.boundary.clear();
        self.stack.clear();
        self.mark[seed as usize] = g;
        self.stack.push(seed);
        while let Some(t) = self.stack.pop() {
            self.cavity.push(t);
            let v = self.tv[t as usize];
            for k in 0..3 {
                let nb = self.tn[t as usize][k];
                if self.mark[nb as usize] == g {
                    continue;
                }
                let constrained = self.tc[t as usize] & (1 << k) != 0;
                let (u, w) = (v[next(k)], v[prev(k)]);
                let grow = if constrained {
                    // Cross a constrained edge only if p lies on it (the edge is then split).
                    u != GHOST
                        && w != GHOST
                        && orient2d(&self.pts[u as usize], &self.pts[w as usize], &p) == 0.0
                        && strictly_between(&self.pts[u as usize], &self.pts[w as usize], &p)
                } else {
                    self.in_conflict(nb, &p)
                };
                if grow {
                    self.mark[nb as usize] = g;
                    self.stack.push(nb);
                } else {
                    self.boundary.push(Boundary {
                        u,
                        w,
                        outside: nb,
                        constrained,
                        new: NONE,
                    });
                }
            }
        }
        // Constrained edges that p splits: remembered as vertex pairs so the halves can be marked.
        let mut split: [(u32, u32); 2] = [(NONE, NONE); 2];
        let mut n_split = 0;
        for &t in &self.cavity {
            let v = self.tv[t as usize];
            for k in 0..3 {
                if self.tc[t as usize] & (1 << k) != 0 {
                    let nb = self.tn[t as usize][k];
                    if self.mark[nb as usize] == g && n_split < 2 {
                        let (u, w) = (v[next(k)], v[prev(k)]);
                        if !split[..n_split].contains(&(w, u)) {
                            split[n_split] = (u, w);
                            n_split += 1;
                        }
                    }
                }
            }
        }
        for idx in 0..self.cavity.len() {
            let t = self.cavity[idx];
            self.release(t);
        }
        // One new triangle per boundary edge.
        for bi in 0..self.boundary.len() {
            let Boundary {
                u,
                w,
                outside,
                constrained,
                ..
            } = self.boundary[bi];
            let tri = if u == GHOST {
                [w, i, GHOST]
            } else if w == GHOST {
                [i, u, GHOST]
            } else {
                [u, w, i]
            };
            let nt = self.alloc(tri);
            self.boundary[bi].new = nt;
            let opp = self.index_of(nt, i);
            self.tn[nt as usize][opp] = outside;
            if constrained {
                self.tc[nt as usize] |= 1 << opp;
            }
            // The outside triangle pointed at a cavity triangle across this edge.
            let ov = self.tv[outside as usize];
            let k_out = (0..3)
                .find(|&k| ov[next(k)] == w && ov[prev(k)] == u)
                .unwrap_or(0);
            self.tn[outside as usize][k_out] = nt;
            if u == GHOST {
                self.link_ghost = nt;
            } else {
                self.link[u as usize] = nt;
                self.vt[u as usize] = nt;
            }
        }
        // Link consecutive new triangles: [u, w, p] meets the triangle starting at w along (w, p).
        for bi in 0..self.boundary.len() {
            let Boundary { u, w, new: t, .. } = self.boundary[bi];
            let t_w = if w == GHOST {
                self.link_ghost
            } else {
                self.link[w as usize]
            };
            let k_t = self.index_of(t, u); // edge (w, p) is opposite u
            self.tn[t as usize][k_t] = t_w;
            // In t_w = [w, x, p], edge (p, w) is opposite x, its other boundary vertex.
            let x = {
                let tv = self.tv[t_w as usize];
                let kw = self.index_of(t_w, w);
                let kp = self.index_of(t_w, i);
                tv[3 - kw - kp]
            };
            let k_w = self.index_of(t_w, x);
            self.tn[t_w as usize][k_w] = t;
        }
        // Mark the halves of split constraints.
        for &(a, b) in &split[..n_split] {
            for half in [(a, i), (i, b)] {
                self.mark_constrained(half.0, half.1);
            }
        }
        self.vt[i as usize] = self.boundary[0].new;
        self.last = self.boundary[0].new;
    }

    /// Iterates over the live triangles incident to vertex `v`, counter-clockwise.
    pub(crate) fn star(&self, v: u32) -> Star<'_> {
        let start = self.vt[v as usize];
        Star {
            mesh: self,
            v,
            start,
            current: start,
            done: start == NONE,
        }
    }

    /// Finds the triangle and edge index of directed edge `a → b` (a triangle with `a` then `b`
    /// in counter-clockwise order, so the edge is opposite the third vertex).
    pub(crate) fn find_edge(&self, a: u32, b: u32) -> Option<(u32, usize)> {
        for t in self.star(a) {
            let ka = self.index_of(t, a);
            if self.tv[t as usize][next(ka)] == b {
                return Some((t, prev(ka)));
            }
        }
        None
    }

    /// Marks the edge between vertices `a` and `b` constrained on both sides. Returns false if
    /// there is no such edge.
    pub(crate) fn mark_constrained(&mut self, a: u32, b: u32) -> bool {
        let Some((t, k)) = self.find_edge(a, b).or_else(|| self.find_edge(b, a)) else {
            return false;
        };
        self.tc[t as usize] |= 1 << k;
        let nb = self.tn[t as usize][k];
        let kn = self.neighbor_index(nb, t);
        self.tc[nb as usize] |= 1 << kn;
        true
    }

    /// Iterates over live finite triangle ids.
    pub(crate) fn finite_triangles(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.tv.len() as u32).filter(move |&t| self.is_alive(t) && !self.is_ghost(t))
    }

    /// Replaces the two triangles on either side of the edge `k` of `t` by the two triangles on the
    /// other diagonal of their quadrilateral. The caller guarantees the quadrilateral is convex.
    /// Returns the two new triangles, the first containing the old `tv[t][k]`.
    pub(crate) fn flip(&mut self, t: u32, k: usize) -> (u32, u32) {
        let u = self.tn[t as usize][k];
        let ku = self.neighbor_index(u, t);
        let tv = self.tv[t as usize];
        let uv = self.tv[u as usize];
        let (a, b, c) = (tv[k], tv[next(k)], tv[prev(k)]); // t = [a, b, c], edge (b, c)
        let d = uv[ku]; // u = [d, c, b]
        let n_ab = self.tn[t as usize][prev(k)]; // across (a, b)
        let n_ca = self.tn[t as usize][next(k)]; // across (c, a)
        let n_bd = self.tn[u as usize][next(ku)]; // across (b, d)
        let n_dc = self.tn[u as usize][prev(ku)]; // across (d, c)
        let c_ab = self.tc[t as usize] >> prev(k) & 1;
        let c_ca = self.tc[t as usize] >> next(k) & 1;
        let c_bd = self.tc[u as usize] >> next(ku) & 1;
        let c_dc = self.tc[u as usize] >> prev(ku) & 1;
        // New t = [a, b, d], new u = [a, d, c].
        self.tv[t as usize] = [a, b, d];
        self.tn[t as usize] = [n_bd, u, n_ab];
        self.tc[t as usize] = (c_bd as u8) | ((c_ab as u8) << 2);
        self.tv[u as usize] = [a, d, c];
        self.tn[u as usize] = [n_dc, n_ca, t];
        self.tc[u as usize] = (c_dc as u8) | ((c_ca as u8) << 1);
        // Outer neighbours that changed sides.
        let kb = self.neighbor_index(n_bd, u);
        self.tn[n_bd as usize][kb] = t;
        let kc = self.neighbor_index(n_ca, t);
        self.tn[n_ca as usize][kc] = u;
        for (v, tri) in [(a, t), (b, t), (d, t), (c, u)] {
            if v != GHOST {
                self.vt[v as usize] = tri;
            }
        }
        (t, u)
    }

    /// Whether the edge `k` of live finite triangle `t` is locally Delaunay (perturbed) or is
    /// constrained or on the hull.
    pub(crate) fn is_locally_delaunay(&self, t: u32, k: usize) -> bool {
        if self.tc[t as usize] & (1 << k) != 0 {
            return true;
        }
        let u = self.tn[t as usize][k];
        if self.is_ghost(u) || self.is_ghost(t) {
            return true;
        }
        let ku = self.neighbor_index(u, t);
        let d = self.tv[u as usize][ku];
        let v = self.tv[t as usize];
        incircle_sos(
            self.point(v[0]),
            self.point(v[1]),
            self.point(v[2]),
            self.point(d),
        ) < 0
    }

    /// Number of live slots (for sizing per-triangle arrays).
    pub(crate) fn slots(&self) -> usize {
        self.tv.len()
    }

    /// Appends a point that is not yet a vertex, returning its id.
    pub(crate) fn push_point(&mut self, p: [f64; 2]) -> u32 {
        self.pts.push(p);
        self.vt.push(NONE);
        self.link.push(NONE);
        (self.pts.len() - 1) as u32
    }
}

/// Counter-clockwise iterator over the triangles around a vertex.
pub(crate) struct Star<'a> {
    mesh: &'a Mesh2,
    v: u32,
    start: u32,
    current: u32,
    done: bool,
}

impl Iterator for Star<'_> {
    type Item = u32;

    fn next(&mut self) -> Option<u32> {
        if self.done {
            return None;
        }
        let t = self.current;
        // Counter-clockwise around v: cross the edge (prev, v), which is opposite next(k).
        let k = self.mesh.index_of(t, self.v);
        let nb = self.mesh.tn[t as usize][next(k)];
        self.current = nb;
        if nb == self.start || nb == NONE {
            self.done = true;
        }
        Some(t)
    }
}
