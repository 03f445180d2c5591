//! The mutable 3D tetrahedral mesh behind [`crate::Triangulation3`] and
//! [`crate::DelaunayMesh3`]: tetrahedra with vertex and neighbour quadruples, closed into a
//! topological 3-sphere by *ghost* tetrahedra that share a vertex at infinity, and updated by
//! Bowyer–Watson insertion.
//!
//! ```text
//!              v3
//!             /|\             Tetrahedron t = [v0, v1, v2, v3], positively oriented:
//!            / | \              orient3d(v0, v1, v2, v3) > 0.
//!           /  |  \           Facet k is the facet opposite vertex k, and
//!          /   |   \          neighbours[t][k] is the tetrahedron across it.
//!        v0 ---|--- v2
//!          \   |   /          Replacing v_k by a point p gives a positive tetrahedron exactly
//!           \  |  /           when p is on the same side of facet k as v_k.
//!            \ | /
//!              v1
//! ```
//!
//! A ghost tetrahedron `[a, b, c, GHOST]` sits on the hull facet `(a, b, c)`, which is
//! counter-clockwise seen from outside: `orient3d(a, b, c, p) > 0` exactly when `p` is strictly
//! beyond it. So a ghost is "positively oriented" with the vertex at infinity in the place of an
//! outside point, and the rule "replace vertex k by p" works for ghosts too. The ghost vertex is
//! always stored in position 3.
//!
//! Neighbours are stored *packed*: `(tetrahedron << 2) | mirror`, where `mirror` is the index of
//! the shared facet in the neighbour. That saves a search on every step of a walk or a cavity
//! search, and limits a mesh to 2^30 tetrahedron slots ([`MAX_SLOTS`]); insertion reports
//! [`crate::Error::TooManySimplices`] instead of going past it. Slots of deleted tetrahedra are
//! recycled through a free list, so tetrahedron ids stay valid until the tetrahedron is destroyed.

use std::sync::atomic::AtomicU32;
use std::sync::atomic::Ordering::Relaxed;

use crate::Error;
use crate::filter3::{insphere_sos, orient3d_sign};

/// The vertex at infinity shared by all ghost tetrahedra.
pub(crate) const GHOST: u32 = u32::MAX;
/// No tetrahedron / no vertex.
pub(crate) const NONE: u32 = u32::MAX;
/// Marks the vertex quadruple of a deleted tetrahedron slot.
pub(crate) const DEAD: u32 = u32::MAX - 1;
/// Largest number of tetrahedron slots (ghosts included): neighbour ids are packed with 2 bits
/// of facet index into a `u32`.
pub(crate) const MAX_SLOTS: usize = 1 << 30;

/// Cavity-search mark: in conflict.
const IN: u8 = 1;
/// Cavity-search mark: tested, not in conflict.
const OUT: u8 = 2;

/// Facet `k` of a positive tetrahedron, as vertex positions ordered counter-clockwise seen from
/// outside the tetrahedron.
pub(crate) const FACET_OUT: [[usize; 3]; 4] = [[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]];

/// For a positive tetrahedron whose new point is at position `k`: its three facets `j != k`
/// through the new point, each as `(j, x, y)` with `x`, `y` the facet's other two vertex
/// positions in the order they follow the new point counter-clockwise seen from outside, so
/// that facet `j` is `(k, x, y)` seen from outside. The tetrahedron across facet `j`, also
/// positive, sees the same facet as `(k, y, x)`: the directed edge `x → y` of one is `y → x` of
/// the other.
const SIDES: [[(usize, usize, usize); 3]; 4] = {
    let mut table = [[(0, 0, 0); 3]; 4];
    let mut k = 0;
    while k < 4 {
        let mut j = 0;
        let mut n = 0;
        while j < 4 {
            if j != k {
                let f = FACET_OUT[j];
                let at = if f[0] == k {
                    0
                } else if f[1] == k {
                    1
                } else {
                    2
                };
                table[k][n] = (j, f[(at + 1) % 3], f[(at + 2) % 3]);
                n += 1;
            }
            j += 1;
        }
        k += 1;
    }
    table
};

/// Where a walk from a hint ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Walk {
    /// `p` is inside or on the boundary of finite tetrahedron `t`.
    Inside(u32),
    /// `p` is strictly beyond the hull facet of ghost tetrahedron `t`.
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

/// A facet on the boundary of the cavity, with the new tetrahedron to build on it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Boundary {
    /// The cavity tetrahedron's vertices with the facet's opposite vertex replaced by the new
    /// point: the new tetrahedron, positively oriented.
    pub(crate) v: [u32; 4],
    /// Position of the new point in `v` (the index of the boundary facet).
    pub(crate) k: u8,
    /// The packed neighbour outside the cavity across the facet.
    pub(crate) outside: u32,
}

/// Open-addressing table from an undirected edge to the new tetrahedron facet waiting for its
/// partner, reset in O(1) per insertion by a stamp.
#[derive(Debug, Clone, Default)]
pub(crate) struct EdgeTable {
    /// `(key, value, stamp)`; an entry is live when its stamp is the current one.
    slots: Vec<(u64, u32, u32)>,
    stamp: u32,
    bits: u32,
}

impl EdgeTable {
    /// Prepares for up to `n` entries.
    fn reset(&mut self, n: usize) {
        let want = (2 * n).next_power_of_two().max(64);
        if self.slots.len() < want {
            self.slots = vec![(0, 0, 0); want];
            self.stamp = 0;
            self.bits = want.trailing_zeros();
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.slots.iter_mut().for_each(|s| s.2 = 0);
            self.stamp = 1;
        }
    }

    /// Stores `val` under `key`, which must not be stored yet.
    #[inline]
    fn insert(&mut self, key: u64, val: u32) {
        let mask = self.slots.len() - 1;
        let mut i = (key.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (64 - self.bits)) as usize;
        loop {
            let slot = &mut self.slots[i & mask];
            if slot.2 != self.stamp {
                *slot = (key, val, self.stamp);
                return;
            }
            i += 1;
        }
    }

    /// The value stored under `key`, if any.
    #[inline]
    fn get(&self, key: u64) -> Option<u32> {
        let mask = self.slots.len() - 1;
        let mut i = (key.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> (64 - self.bits)) as usize;
        loop {
            let slot = &self.slots[i & mask];
            if slot.2 != self.stamp {
                return None;
            }
            if slot.0 == key {
                return Some(slot.1);
            }
            i += 1;
        }
    }
}

/// Key of the directed edge `a → b`.
#[inline(always)]
fn edge_key(a: u32, b: u32) -> u64 {
    (u64::from(a) << 32) | u64::from(b)
}

/// Per-thread scratch of a cavity search, kept to avoid allocation per insertion.
#[derive(Debug, Clone, Default)]
pub(crate) struct CavityScratch {
    /// Per slot: 0, or [`IN`] / [`OUT`] during a cavity search (reset after it). One byte per
    /// slot keeps the array small enough to stay in cache.
    marks: Vec<u8>,
    stack: Vec<u32>,
    /// The tetrahedra in conflict.
    pub(crate) cavity: Vec<u32>,
    /// The facets around the cavity.
    pub(crate) boundary: Vec<Boundary>,
    table: EdgeTable,
}

impl CavityScratch {
    /// Makes room for marks on `slots` tetrahedron slots.
    pub(crate) fn fit(&mut self, slots: usize) {
        if self.marks.len() < slots {
            self.marks.resize(slots + slots / 2 + 16, 0);
        }
    }

    /// Gives every buffer room for cavities of up to `facets` boundary facets, so that a search
    /// rarely reallocates. Two threads' scratches made this way never share a cache line at
    /// the (hot) start of a buffer.
    pub(crate) fn reserve(&mut self, facets: usize) {
        self.stack.reserve(facets);
        self.cavity.reserve(facets);
        self.boundary.reserve(facets);
        self.table.reset(facets);
    }

    /// Clears the marks a (complete or stopped) cavity search left.
    pub(crate) fn clear_marks(&mut self) {
        for &t in self.cavity.iter().chain(&self.stack) {
            self.marks[t as usize] = 0;
        }
        for b in &self.boundary {
            self.marks[(b.outside >> 2) as usize] = 0;
        }
    }

    /// Links the new tetrahedra `ids` of a star (one per facet of `self.boundary`, vertices
    /// already set) to each other and to the tetrahedra outside the cavity.
    ///
    /// Two passes over the star: the first files every new facet under its directed edge (see
    /// [`SIDES`]), the second looks up the reversed edge. Every look-up finds its partner, so
    /// neither pass has a branch that goes both ways (pairing in one pass would store or find
    /// at random).
    pub(crate) fn link(&mut self, tets: &[Tet], ids: &[u32]) {
        let table = &mut self.table;
        table.reset(3 * self.boundary.len());
        for (&nt, &Boundary { v, k, outside }) in ids.iter().zip(&self.boundary) {
            let k = k as usize;
            tets[nt as usize].set_n(k, outside);
            tets[(outside >> 2) as usize].set_n((outside & 3) as usize, (nt << 2) | k as u32);
            for (j, x, y) in SIDES[k] {
                table.insert(edge_key(v[x], v[y]), (nt << 2) | j as u32);
            }
        }
        for (&nt, &Boundary { v, k, .. }) in ids.iter().zip(&self.boundary) {
            let k = k as usize;
            for (j, x, y) in SIDES[k] {
                if let Some(there) = table.get(edge_key(v[y], v[x])) {
                    tets[nt as usize].set_n(j, there);
                }
            }
        }
    }
}

/// One tetrahedron slot: vertices and packed neighbours side by side, so that one cache line
/// serves both (the cavity search is bound by memory latency).
///
/// The fields are atomics so that the parallel insertion phase ([`crate::par3`]) can let two
/// threads edit disjoint parts of one mesh through a shared reference. All accesses are
/// `Relaxed` (plain loads and stores on common hardware); the threads never touch the same
/// word in a phase, and phases are ordered by the thread join.
#[derive(Debug)]
#[repr(C, align(32))]
pub(crate) struct Tet {
    /// Vertices, positively oriented; `[DEAD; 4]` for a free slot.
    v: [AtomicU32; 4],
    /// Packed neighbours: `n[k] = (u << 2) | m` when `u` is across facet `k` and the same facet
    /// is facet `m` of `u`.
    n: [AtomicU32; 4],
}

impl Tet {
    /// A slot holding vertices `v` and neighbours `n`.
    pub(crate) fn new(v: [u32; 4], n: [u32; 4]) -> Self {
        Tet {
            v: v.map(AtomicU32::new),
            n: n.map(AtomicU32::new),
        }
    }

    /// A free slot.
    pub(crate) fn dead() -> Self {
        Tet::new([DEAD; 4], [NONE; 4])
    }

    /// The vertices.
    #[inline(always)]
    pub(crate) fn v(&self) -> [u32; 4] {
        [
            self.v[0].load(Relaxed),
            self.v[1].load(Relaxed),
            self.v[2].load(Relaxed),
            self.v[3].load(Relaxed),
        ]
    }

    /// Vertex `k`.
    #[inline(always)]
    pub(crate) fn vk(&self, k: usize) -> u32 {
        self.v[k].load(Relaxed)
    }

    /// The packed neighbours.
    #[inline(always)]
    pub(crate) fn n(&self) -> [u32; 4] {
        [
            self.n[0].load(Relaxed),
            self.n[1].load(Relaxed),
            self.n[2].load(Relaxed),
            self.n[3].load(Relaxed),
        ]
    }

    /// Packed neighbour `k`.
    #[inline(always)]
    pub(crate) fn nk(&self, k: usize) -> u32 {
        self.n[k].load(Relaxed)
    }

    /// Sets the vertices.
    #[inline(always)]
    pub(crate) fn set_v(&self, v: [u32; 4]) {
        for (slot, x) in self.v.iter().zip(v) {
            slot.store(x, Relaxed);
        }
    }

    /// Sets packed neighbour `k`.
    #[inline(always)]
    pub(crate) fn set_n(&self, k: usize, x: u32) {
        self.n[k].store(x, Relaxed);
    }
}

impl Clone for Tet {
    fn clone(&self) -> Self {
        Tet::new(self.v(), self.n())
    }
}

/// Mutable tetrahedral mesh with ghost tetrahedra (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct Mesh3 {
    /// All points; vertex ids are indices into this.
    pub(crate) pts: Vec<[f64; 3]>,
    /// The tetrahedron slots.
    pub(crate) tets: Vec<Tet>,
    /// For each point, one live tetrahedron incident to it, or `NONE` if it is not a vertex.
    /// Maintained only while `track_vertices` is set (bulk builds rebuild it at the end).
    pub(crate) vt: Vec<u32>,
    track_vertices: bool,
    free: Vec<u32>,
    /// Number of live tetrahedra, ghosts included.
    live: usize,
    /// Number of live ghost tetrahedra.
    ghosts: usize,
    /// Start of the next walk.
    last: u32,
    rng: u32,
    // Scratch, kept to avoid allocation per insertion.
    /// Per slot: 0, or [`IN`] / [`OUT`] during a cavity search (reset after it). One byte per
    /// slot keeps the array small enough to stay in cache.
    scratch: CavityScratch,
    /// The scratches of the two threads of [`crate::par3`], kept between its passes so that
    /// their mark arrays are allocated (and their pages touched) once.
    pub(crate) side_scratch: [CavityScratch; 2],
    /// Tetrahedra created by the last insertion (the first is the new point's last-touched
    /// tetrahedron).
    pub(crate) created: Vec<u32>,
    /// While recording: every slot released or allocated since recording began, in order.
    pub(crate) edits: Option<Vec<u32>>,
}

/// Whether `p` is in conflict with the ghost on hull facet `(a, b, c)` (counter-clockwise seen
/// from outside), whose finite tetrahedron on the inner side is `inner` (positively oriented):
/// `p` strictly beyond the facet, or coplanar with it and inside its perturbed circumcircle.
/// See [`Mesh3::in_conflict`].
#[inline]
pub(crate) fn ghost_conflict(
    a: &[f64; 3],
    b: &[f64; 3],
    c: &[f64; 3],
    inner: [&[f64; 3]; 4],
    p: &[f64; 3],
) -> bool {
    let o = orient3d_sign(a, b, c, p);
    if o != 0 {
        return o > 0;
    }
    insphere_sos(inner[0], inner[1], inner[2], inner[3], p) > 0
}

/// Xorshift32 step.
#[inline(always)]
pub(crate) fn xorshift(state: &mut u32) -> u32 {
    let mut x = *state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *state = x;
    x
}

impl Mesh3 {
    /// A mesh of one positively oriented tetrahedron `a, b, c, d` of `pts` and its four ghosts.
    pub(crate) fn new(pts: Vec<[f64; 3]>, a: u32, b: u32, c: u32, d: u32) -> Self {
        debug_assert!(
            orient3d_sign(
                &pts[a as usize],
                &pts[b as usize],
                &pts[c as usize],
                &pts[d as usize]
            ) > 0
        );
        let n = pts.len();
        // About 6.75 tetrahedra per point, plus the slots the parallel rounds reserve.
        let cap = 7 * n + n / 2 + 4096;
        let mut m = Mesh3 {
            pts,
            tets: Vec::with_capacity(cap),
            vt: vec![NONE; n],
            track_vertices: true,
            free: Vec::new(),
            live: 0,
            ghosts: 0,
            last: 0,
            rng: 0x9e37_79b9,
            scratch: CavityScratch::default(),
            side_scratch: Default::default(),
            created: Vec::new(),
            edits: None,
        };
        let v = [a, b, c, d];
        let t0 = m.alloc(v);
        let mut ghosts = [0u32; 4];
        for (k, g) in ghosts.iter_mut().enumerate() {
            let f = FACET_OUT[k];
            *g = m.alloc([v[f[0]], v[f[1]], v[f[2]], GHOST]);
        }
        // Link every pair of the five tetrahedra that shares a facet (three vertices).
        let all = [t0, ghosts[0], ghosts[1], ghosts[2], ghosts[3]];
        for &s in &all {
            for &u in &all {
                if s == u {
                    continue;
                }
                let sv = m.tets[s as usize].v();
                let uv = m.tets[u as usize].v();
                let shared = sv.iter().filter(|x| uv.contains(x)).count();
                if shared == 3 {
                    let ks = (0..4).find(|&k| !uv.contains(&sv[k])).unwrap_or(0);
                    let ku = (0..4).find(|&k| !sv.contains(&uv[k])).unwrap_or(0);
                    m.tets[s as usize].set_n(ks, (u << 2) | ku as u32);
                }
            }
        }
        for x in v {
            m.vt[x as usize] = t0;
        }
        m.last = t0;
        m
    }

    #[inline]
    pub(crate) fn alloc(&mut self, v: [u32; 4]) -> u32 {
        self.live += 1;
        if v[3] == GHOST {
            self.ghosts += 1;
        }
        let t = if let Some(t) = self.free.pop() {
            self.tets[t as usize].set_v(v);
            t
        } else {
            self.tets.push(Tet::new(v, [NONE; 4]));
            (self.tets.len() - 1) as u32
        };
        if let Some(log) = &mut self.edits {
            log.push(t);
        }
        t
    }

    #[inline]
    pub(crate) fn release(&mut self, t: u32) {
        if self.tets[t as usize].vk(3) == GHOST {
            self.ghosts -= 1;
        }
        self.tets[t as usize].set_v([DEAD; 4]);
        self.live -= 1;
        self.free.push(t);
        if let Some(log) = &mut self.edits {
            log.push(t);
        }
    }

    /// Appends `count` free slots (for the parallel phase to hand out; see [`crate::par3`]).
    pub(crate) fn grow_dead(&mut self, count: usize) {
        use rayon::prelude::*;
        // In parallel: for large counts most of the time goes to first touching the pages.
        self.tets
            .par_extend(rayon::iter::repeat_n(Tet::dead(), count).with_min_len(1 << 16));
    }

    /// Takes the free-slot list (for the parallel phase).
    pub(crate) fn take_free(&mut self) -> Vec<u32> {
        std::mem::take(&mut self.free)
    }

    /// Adds dead slots to the free-slot list (after the parallel phase).
    pub(crate) fn give_free(&mut self, slots: Vec<u32>) {
        self.free.extend(slots);
    }

    /// Applies the parallel phase's changes to the live and ghost tetrahedron counts.
    pub(crate) fn adjust_counts(&mut self, live: isize, ghosts: isize) {
        self.live = self.live.saturating_add_signed(live);
        self.ghosts = self.ghosts.saturating_add_signed(ghosts);
    }

    /// Sets the start of the next walk to live tetrahedron `t`.
    pub(crate) fn set_last(&mut self, t: u32) {
        self.last = t;
    }

    /// Whether slot `t` exists and holds a live tetrahedron.
    #[inline]
    pub(crate) fn is_alive(&self, t: u32) -> bool {
        (t as usize) < self.tets.len() && self.tets[t as usize].vk(0) != DEAD
    }

    /// Whether live tetrahedron `t` is a ghost.
    #[inline]
    pub(crate) fn is_ghost(&self, t: u32) -> bool {
        self.tets[t as usize].vk(3) == GHOST
    }

    /// Number of live finite tetrahedra.
    pub(crate) fn finite_count(&self) -> usize {
        self.live - self.ghosts
    }

    /// Number of live ghost tetrahedra (= hull facets).
    pub(crate) fn ghost_count(&self) -> usize {
        self.ghosts
    }

    /// Number of free slots.
    pub(crate) fn free_len(&self) -> usize {
        self.free.len()
    }

    /// Number of slots (for sizing per-tetrahedron arrays).
    pub(crate) fn slots(&self) -> usize {
        self.tets.len()
    }

    /// Stops maintaining the vertex → tetrahedron map (for bulk builds; see
    /// [`Self::rebuild_vertex_map`]).
    pub(crate) fn set_track_vertices(&mut self, on: bool) {
        self.track_vertices = on;
    }

    /// Recomputes the vertex → tetrahedron map, preferring finite tetrahedra.
    pub(crate) fn rebuild_vertex_map(&mut self) {
        self.vt.iter_mut().for_each(|x| *x = NONE);
        for t in 0..self.tets.len() {
            let v = self.tets[t].v();
            if v[0] == DEAD {
                continue;
            }
            let ghost = v[3] == GHOST;
            for &x in &v {
                if x == GHOST {
                    continue;
                }
                let slot = &mut self.vt[x as usize];
                if *slot == NONE || !ghost {
                    *slot = t as u32;
                }
            }
        }
    }

    /// A live tetrahedron to start a walk from: `hint` if it is live, else the last one created.
    fn start(&self, hint: u32) -> u32 {
        if self.is_alive(hint) {
            return hint;
        }
        if self.is_alive(self.last) {
            return self.last;
        }
        (0..self.tets.len() as u32)
            .find(|&t| self.is_alive(t))
            .unwrap_or(0)
    }

    /// Remembering stochastic walk (Devillers, Pion and Teillaud, "Walking in a triangulation",
    /// 2002) from `hint` towards `p`; terminates with probability 1 on any triangulation.
    pub(crate) fn walk_with(&self, p: &[f64; 3], hint: u32, rng: &mut u32) -> Walk {
        let mut t = self.start(hint);
        if self.is_ghost(t) {
            t = self.tets[t as usize].nk(3) >> 2;
        }
        // Every tetrahedron is allowed, so the walk is never stopped.
        self.walk_within(p, t, rng, |_| true)
            .unwrap_or(Walk::Inside(t))
    }

    /// The walk of [`Self::walk_with`] from live finite tetrahedron `t`, kept to the
    /// tetrahedra `allowed` accepts: `None` as soon as it would enter another one. `t` itself
    /// must be allowed. Reads only `t`'s and the allowed tetrahedra's neighbours.
    #[inline]
    pub(crate) fn walk_within(
        &self,
        p: &[f64; 3],
        mut t: u32,
        rng: &mut u32,
        allowed: impl Fn(u32) -> bool,
    ) -> Option<Walk> {
        let mut came_from = NONE;
        loop {
            let tet = &self.tets[t as usize];
            let v = tet.v();
            let n = tet.n();
            let q = [
                &self.pts[v[0] as usize],
                &self.pts[v[1] as usize],
                &self.pts[v[2] as usize],
                &self.pts[v[3] as usize],
            ];
            let r = xorshift(rng) as usize;
            let mut moved = false;
            for i in 0..4 {
                let k = (r + i) & 3;
                let nb = n[k] >> 2;
                if nb == came_from {
                    continue;
                }
                let mut s = q;
                s[k] = p;
                if orient3d_sign(s[0], s[1], s[2], s[3]) < 0 {
                    if !allowed(nb) {
                        return None;
                    }
                    if self.is_ghost(nb) {
                        return Some(Walk::Outside(nb));
                    }
                    came_from = t;
                    t = nb;
                    moved = true;
                    break;
                }
            }
            if !moved {
                // The facet we came through need not be re-tested: p is on its far side or on it.
                return Some(Walk::Inside(t));
            }
        }
    }

    /// [`Self::walk_with`] with the mesh's own generator, starting from the last insertion when
    /// `hint` is not live.
    pub(crate) fn walk(&mut self, p: &[f64; 3], hint: u32) -> Walk {
        let mut rng = self.rng;
        let w = self.walk_with(p, hint, &mut rng);
        self.rng = rng;
        w
    }

    /// Whether point `p` is in conflict with live tetrahedron `t`: strictly inside its
    /// (perturbed) circumsphere; for a ghost on hull facet `F`, strictly beyond `F`, or coplanar
    /// with `F` and inside its (perturbed) circumcircle.
    ///
    /// For `p` coplanar with `F` the ghost's test is the in-sphere test of the finite tetrahedron
    /// on the other side of `F`: a sphere through `F` meets `F`'s plane in `F`'s circumcircle, and
    /// under the perturbation the fourth vertex's coefficient vanishes (it multiplies the
    /// orientation of `F` and `p`, zero), so what remains is the in-plane rule. That is the same
    /// answer as the limit of a far point beyond `F` (see `docs/triangulate.md`), so the ghost
    /// and the finite tetrahedron always agree about a coplanar point and no flat tetrahedron
    /// is ever built.
    #[inline]
    pub(crate) fn in_conflict(&self, t: u32, p: &[f64; 3]) -> bool {
        let v = self.tets[t as usize].v();
        let a = &self.pts[v[0] as usize];
        let b = &self.pts[v[1] as usize];
        let c = &self.pts[v[2] as usize];
        if v[3] == GHOST {
            let inner = self.tets[t as usize].nk(3) >> 2;
            let w = self.tets[inner as usize].v().map(|x| &self.pts[x as usize]);
            ghost_conflict(a, b, c, w, p)
        } else {
            insphere_sos(a, b, c, &self.pts[v[3] as usize], p) > 0
        }
    }

    /// Inserts point `i` (an index into `pts`) by Bowyer–Watson.
    ///
    /// # Errors
    ///
    /// [`Error::TooManySimplices`] if the mesh would outgrow [`MAX_SLOTS`]; the mesh is then
    /// unchanged.
    pub(crate) fn insert(&mut self, i: u32) -> Result<Inserted, Error> {
        let p = self.pts[i as usize];
        let seed = match self.walk(&p, self.last) {
            Walk::Inside(t) => {
                for v in self.tets[t as usize].v() {
                    if self.pts[v as usize] == p {
                        return Ok(Inserted::Duplicate(v));
                    }
                }
                t
            }
            Walk::Outside(t) => t,
        };
        self.insert_from_seed(i, seed)?;
        Ok(Inserted::New)
    }

    /// Bowyer–Watson insertion of point `i`, not yet a vertex, whose conflict region contains
    /// tetrahedron `seed`.
    pub(crate) fn insert_from_seed(&mut self, i: u32, seed: u32) -> Result<(), Error> {
        let mut scratch = std::mem::take(&mut self.scratch);
        scratch.fit(self.tets.len());
        // Every tetrahedron is allowed, so the search always completes.
        let _complete = self.search_cavity(i, seed, &mut scratch, |_| true);
        scratch.clear_marks();
        let result = self.apply_cavity(&mut scratch);
        self.scratch = scratch;
        result
    }

    /// Finds the conflict region of point `i` grown from `seed` (which must be in conflict):
    /// the tetrahedra to destroy in `cavity`, the facets around them in `boundary`. Reads the
    /// mesh only; `marks` must be 0 for every slot and is left marked on the cavity and the
    /// tetrahedra across its boundary (see [`CavityScratch::clear_marks`]).
    ///
    /// Returns `false`, with the search incomplete, if a tetrahedron in conflict is not
    /// `allowed`; only allowed tetrahedra (and `seed`, which must be allowed) have their
    /// neighbours read.
    #[inline]
    pub(crate) fn search_cavity(
        &self,
        i: u32,
        seed: u32,
        scratch: &mut CavityScratch,
        allowed: impl Fn(u32) -> bool,
    ) -> bool {
        let p = self.pts[i as usize];
        let CavityScratch {
            marks,
            stack,
            cavity,
            boundary,
            ..
        } = scratch;
        cavity.clear();
        boundary.clear();
        stack.clear();
        marks[seed as usize] = IN;
        stack.push(seed);
        while let Some(t) = stack.pop() {
            cavity.push(t);
            let tet = &self.tets[t as usize];
            let tv = tet.v();
            let n = tet.n();
            for (k, nbp) in n.into_iter().enumerate() {
                let nb = nbp >> 2;
                let m = marks[nb as usize];
                if m == IN {
                    continue;
                }
                let conflict = m != OUT && self.in_conflict(nb, &p);
                if conflict {
                    marks[nb as usize] = IN;
                    if !allowed(nb) {
                        stack.push(nb);
                        return false;
                    }
                    stack.push(nb);
                } else {
                    marks[nb as usize] = OUT;
                    let mut v = tv;
                    v[k] = i;
                    boundary.push(Boundary {
                        v,
                        k: k as u8,
                        outside: nbp,
                    });
                }
            }
        }
        true
    }

    /// Replaces the tetrahedra of `scratch.cavity` by the star of the new point on
    /// `scratch.boundary` (both from [`Self::search_cavity`] on the current mesh).
    ///
    /// # Errors
    ///
    /// [`Error::TooManySimplices`] if the mesh would outgrow [`MAX_SLOTS`]; the mesh is then
    /// unchanged.
    fn apply_cavity(&mut self, scratch: &mut CavityScratch) -> Result<(), Error> {
        let needed = scratch.boundary.len();
        let reusable = scratch.cavity.len() + self.free.len();
        if needed > reusable && self.tets.len() + (needed - reusable) > MAX_SLOTS {
            return Err(Error::TooManySimplices { max: MAX_SLOTS });
        }
        for &t in &scratch.cavity {
            self.release(t);
        }
        self.created.clear();
        for b in &scratch.boundary {
            let nt = self.alloc(b.v);
            self.created.push(nt);
        }
        scratch.link(&self.tets, &self.created);
        if self.track_vertices {
            for (&nt, b) in self.created.iter().zip(&scratch.boundary) {
                for &x in &b.v {
                    if x != GHOST {
                        self.vt[x as usize] = nt;
                    }
                }
            }
        }
        self.last = self.created[0];
        Ok(())
    }

    /// Renames vertex `v` to `labels[v]` and replaces the points by `pts` (given in the new
    /// labels). `labels` must be a permutation of the vertex ids.
    pub(crate) fn relabel(&mut self, labels: &[u32], pts: Vec<[f64; 3]>) {
        for tet in &self.tets {
            let v = tet.v();
            if v[0] == DEAD {
                continue;
            }
            tet.set_v(v.map(|x| {
                if x == GHOST {
                    GHOST
                } else {
                    labels[x as usize]
                }
            }));
        }
        self.pts = pts;
        self.vt = vec![NONE; self.pts.len()];
    }

    /// Appends a point that is not yet a vertex, returning its id.
    pub(crate) fn push_point(&mut self, p: [f64; 3]) -> u32 {
        self.pts.push(p);
        self.vt.push(NONE);
        (self.pts.len() - 1) as u32
    }

    /// Removes the last point, which must not be a vertex (undoes [`Self::push_point`]).
    pub(crate) fn pop_point(&mut self) {
        self.pts.pop();
        self.vt.pop();
    }

    /// Iterates over live finite tetrahedron ids.
    pub(crate) fn finite_tetrahedra(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.tets.len() as u32).filter(move |&t| {
            let v = self.tets[t as usize].v();
            v[0] != DEAD && v[3] != GHOST
        })
    }

    /// Iterates over live ghost tetrahedron ids.
    pub(crate) fn ghost_tetrahedra(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.tets.len() as u32).filter(move |&t| {
            let v = self.tets[t as usize].v();
            v[0] != DEAD && v[3] == GHOST
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::{exact_insphere, exact_insphere_lifted, exact_orient3d};

    /// Sets of exactly cocircular points in several planes (axis-aligned and tilted).
    fn circles() -> Vec<Vec<[f64; 3]>> {
        let flat: Vec<[f64; 2]> = vec![
            [5.0, 0.0],
            [3.0, 4.0],
            [0.0, 5.0],
            [-3.0, 4.0],
            [-5.0, 0.0],
            [-4.0, -3.0],
            [0.0, -5.0],
            [4.0, -3.0],
        ];
        let mut sets = vec![
            flat.iter().map(|p| [p[0], p[1], 2.0]).collect::<Vec<_>>(),
            flat.iter().map(|p| [-1.0, p[0], p[1]]).collect(),
            flat.iter().map(|p| [p[1], 7.0, p[0]]).collect(),
        ];
        // The plane x = y: points (s, s, t) with 2s² + t² = 9.
        sets.push(
            [
                [2.0, 2.0, 1.0],
                [2.0, 2.0, -1.0],
                [-2.0, -2.0, 1.0],
                [-2.0, -2.0, -1.0],
                [0.0, 0.0, 3.0],
                [0.0, 0.0, -3.0],
            ]
            .to_vec(),
        );
        // The plane x + y + z = 0 cut with the sphere |p|² = 14: permutations of (1, 2, -3).
        let mut tilted = Vec::new();
        for perm in [
            [0, 1, 2],
            [0, 2, 1],
            [1, 0, 2],
            [1, 2, 0],
            [2, 0, 1],
            [2, 1, 0],
        ] {
            for s in [1.0, -1.0] {
                let v = [1.0 * s, 2.0 * s, -3.0 * s];
                tilted.push([v[perm[0]], v[perm[1]], v[perm[2]]]);
            }
        }
        sets.push(tilted);
        sets
    }

    #[test]
    fn ghost_rule_matches_the_far_point_limit_of_the_lifting() {
        let mut checked = 0;
        let mut ties = 0;
        for set in circles() {
            let n = set.len();
            let centroid: [f64; 3] =
                std::array::from_fn(|k| set.iter().map(|p| p[k]).sum::<f64>() / n as f64);
            for i in 0..n {
                for j in 0..n {
                    for k in 0..n {
                        // Each triangle once per orientation (smallest index first).
                        if i >= j || i >= k || j == k {
                            continue;
                        }
                        let (a, b, c) = (&set[i], &set[j], &set[k]);
                        // Normal of (a, b, c); keep the triples whose outside is +normal.
                        let u: [f64; 3] = std::array::from_fn(|m| b[m] - a[m]);
                        let v: [f64; 3] = std::array::from_fn(|m| c[m] - a[m]);
                        let nrm = [
                            u[1] * v[2] - u[2] * v[1],
                            u[2] * v[0] - u[0] * v[2],
                            u[0] * v[1] - u[1] * v[0],
                        ];
                        let far = std::array::from_fn(|m| centroid[m] + nrm[m] * 1048576.0);
                        let near_in = std::array::from_fn(|m| centroid[m] - nrm[m]);
                        assert_eq!(exact_orient3d(a, b, c, &far), 1);
                        assert_eq!(exact_orient3d(a, b, c, &near_in), -1);
                        // The inner tetrahedron (b, a, c, d) is positive.
                        let inner = [b, a, c, &near_in];
                        // Two cocircular queries per triangle (enough to meet every rank order
                        // over all triangles), and four that are not ties.
                        let mut queries: Vec<[f64; 3]> =
                            vec![set[(k + 1) % n], set[(k + 3 + i) % n]];
                        queries.push(centroid);
                        queries.push(std::array::from_fn(|m| {
                            centroid[m] + 3.0 * (a[m] - centroid[m])
                        }));
                        queries.push(std::array::from_fn(|m| centroid[m] + nrm[m]));
                        queries.push(near_in);
                        for p in &queries {
                            if p == a || p == b || p == c {
                                continue;
                            }
                            let main = exact_insphere(a, b, c, &far, p);
                            let expected = if main != 0 {
                                main
                            } else {
                                exact_insphere_lifted(&[a, b, c, &far, p])
                            };
                            assert_ne!(expected, 0);
                            assert_eq!(
                                ghost_conflict(a, b, c, inner, p),
                                expected > 0,
                                "{a:?} {b:?} {c:?} query {p:?}"
                            );
                            checked += 1;
                            if set.contains(p) {
                                ties += 1;
                            }
                        }
                    }
                }
            }
        }
        assert!(checked > 1500 && ties > 500, "{checked} {ties}");
    }

    #[test]
    fn in_plane_tie_break_is_the_2d_rule_seen_from_outside() {
        // The derivation in docs/triangulate.md: for cocircular coplanar a, b, c, p the sign is
        // that of the first non-zero coefficient, in decreasing lexicographic order of the
        // points, of  +o(b,c,p) for a, −o(a,c,p) for b, +o(a,b,p) for c, −o(a,b,c) for p,
        // where o is the orientation in the plane seen from outside. Check it against the rule
        // the mesh uses.
        use crate::predicates::lex_cmp;
        for set in circles() {
            let n = set.len();
            let centroid: [f64; 3] =
                std::array::from_fn(|k| set.iter().map(|p| p[k]).sum::<f64>() / n as f64);
            for i in 0..n {
                for j in 0..n {
                    for k in 0..n {
                        for l in 0..n {
                            let ids = [i, j, k, l];
                            if (0..4).any(|x| (0..x).any(|y| ids[x] == ids[y])) {
                                continue;
                            }
                            let pts = ids.map(|x| &set[x]);
                            let u: [f64; 3] = std::array::from_fn(|m| pts[1][m] - pts[0][m]);
                            let v: [f64; 3] = std::array::from_fn(|m| pts[2][m] - pts[0][m]);
                            let nrm = [
                                u[1] * v[2] - u[2] * v[1],
                                u[2] * v[0] - u[0] * v[2],
                                u[0] * v[1] - u[1] * v[0],
                            ];
                            let out: [f64; 3] = std::array::from_fn(|m| centroid[m] + nrm[m]);
                            let inn: [f64; 3] = std::array::from_fn(|m| centroid[m] - nrm[m]);
                            let o = |x: &[f64; 3], y: &[f64; 3], z: &[f64; 3]| {
                                exact_orient3d(x, y, z, &out)
                            };
                            let [a, b, c, p] = pts;
                            let coef = [o(b, c, p), -o(a, c, p), o(a, b, p), -o(a, b, c)];
                            let mut order = [0usize, 1, 2, 3];
                            order.sort_by(|&x, &y| lex_cmp(pts[y], pts[x]));
                            let rule = order.iter().map(|&x| coef[x]).find(|&s| s != 0);
                            let inner = [b, a, c, &inn];
                            assert_eq!(
                                rule.map(|s| s > 0),
                                Some(ghost_conflict(a, b, c, inner, p))
                            );
                        }
                    }
                }
            }
        }
    }
}
