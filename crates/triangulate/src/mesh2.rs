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
pub(crate) const DEAD: u32 = u32::MAX - 1;

/// Where a walk from a hint ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Walk {
    /// `p` is inside or on the boundary of finite triangle `t`.
    Inside(u32),
    /// `p` is strictly beyond the hull edge of ghost triangle `t`.
    Outside(u32),
}

/// Which triangles a new point's cavity takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Cavity {
    /// All triangles in conflict (Bowyer–Watson), for unconstrained meshes.
    Delaunay,
    /// Only the triangle(s) containing the point; flips follow.
    Minimal,
}

/// Result of inserting a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Inserted {
    /// The point became a vertex.
    New,
    /// The point coincides with an existing vertex, which is returned.
    Duplicate(u32),
}

/// One triangle slot: 32 bytes, so a triangle's vertices, neighbours and flags share a cache line.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tri {
    /// Vertices, counter-clockwise; `[DEAD; 3]` for a free slot.
    pub(crate) v: [u32; 3],
    /// Neighbours, `n[k]` across edge `k`.
    pub(crate) n: [u32; 3],
    /// Scratch mark for cavity searches (a generation number).
    mark: u32,
    /// Constrained-edge bits: bit `k` set when edge `k` is constrained.
    pub(crate) c: u8,
}

/// Mutable triangle mesh with ghost triangles (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct Mesh2 {
    /// All points; vertex ids are indices into this.
    pub(crate) pts: Vec<[f64; 2]>,
    /// Triangle slots.
    pub(crate) tri: Vec<Tri>,
    /// For each point, one live triangle incident to it, or `NONE` if it is not a vertex.
    pub(crate) vt: Vec<u32>,
    free: Vec<u32>,
    /// Number of live triangles, ghosts included.
    live: usize,
    /// Start of the next walk.
    last: u32,
    /// Whether any edge has ever been constrained (insertion then splits and flips).
    has_constraints: bool,
    rng: u32,
    // Scratch, kept to avoid allocation per insertion.
    generation: u32,
    stack: Vec<u32>,
    cavity: Vec<u32>,
    boundary: Vec<Boundary>,
    link: Vec<u32>,
    link_ghost: u32,
    /// When set, every slot created, destroyed or changed is appended (for incremental users).
    pub(crate) dirty: Option<Vec<u32>>,
}

/// Why a vertex could not be removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum RemoveVertex {
    /// The id is not a vertex.
    NotAVertex,
    /// A constrained edge ends at it.
    Constrained,
    /// It is a corner of the convex hull (removing it would change the hull's shape).
    HullCorner,
}

/// Arrays for building the mesh of `n` points, allocated up front (by whichever thread should
/// own them).
#[derive(Debug, Default)]
pub(crate) struct Storage {
    /// Triangle slots (about `2n`).
    pub(crate) tri: Vec<Tri>,
    /// Points in insertion order.
    pub(crate) pts: Vec<[f64; 2]>,
    /// Vertex-to-triangle map.
    pub(crate) vt: Vec<u32>,
    /// Insertion scratch, one entry per vertex.
    pub(crate) link: Vec<u32>,
    /// Mesh vertex → input index.
    pub(crate) to_input: Vec<u32>,
    /// Input index → representative.
    pub(crate) representative: Vec<u32>,
}

impl Storage {
    /// Room for a mesh of `n` points.
    pub(crate) fn with_capacity(n: usize) -> Self {
        Self::with_room(n, n)
    }

    /// Room for a mesh of `n` points whose slot, point, vertex-to-triangle and vertex-to-input
    /// arrays will later be extended to `room` points.
    pub(crate) fn with_room(n: usize, room: usize) -> Self {
        Storage {
            tri: Vec::with_capacity(2 * room + room / 32 + 64),
            pts: Vec::with_capacity(room),
            vt: Vec::with_capacity(room),
            link: Vec::with_capacity(n),
            to_input: Vec::with_capacity(room),
            representative: Vec::with_capacity(n),
        }
    }
}

impl Tri {
    /// A triangle slot with vertices `v`, neighbours `n`, no constraints and a clear mark.
    #[inline]
    pub(crate) fn new(v: [u32; 3], n: [u32; 3]) -> Self {
        Tri {
            v,
            n,
            mark: 0,
            c: 0,
        }
    }

    /// This slot with vertex ids raised by `vo` and neighbour ids by `so` (free slots and the
    /// ghost vertex stay as they are), for moving a mesh's slots into a larger array.
    #[inline]
    pub(crate) fn shifted(&self, vo: u32, so: u32) -> Self {
        if self.v[0] == DEAD {
            return *self;
        }
        Tri {
            v: self.v.map(|x| if x == GHOST { GHOST } else { x + vo }),
            n: self.n.map(|x| x + so),
            mark: self.mark,
            c: self.c,
        }
    }

    /// A free (deleted) slot.
    #[inline]
    pub(crate) fn dead() -> Self {
        Tri::new([DEAD; 3], [NONE; 3])
    }
}

#[derive(Debug, Clone, Copy)]
struct Boundary {
    /// Edge start and end, counter-clockwise as seen from inside the cavity.
    u: u32,
    w: u32,
    /// The triangle outside the cavity across the edge, and the index of the edge in it.
    outside: u32,
    back: u8,
    /// Whether the edge is constrained.
    constrained: bool,
    /// The new triangle built on this edge, and where `u` and `w` sit in it.
    new: u32,
    pos_u: u8,
    pos_w: u8,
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
    ///
    /// The slot, vertex-to-triangle and link arrays are taken from `storage` (their capacity is
    /// kept, so a caller can decide which thread allocates the large arrays).
    pub(crate) fn new_in(
        pts: Vec<[f64; 2]>,
        a: u32,
        b: u32,
        c: u32,
        storage: &mut Storage,
    ) -> Self {
        debug_assert!(orient2d(&pts[a as usize], &pts[b as usize], &pts[c as usize]) > 0.0);
        let n = pts.len();
        let mut tri = std::mem::take(&mut storage.tri);
        tri.clear();
        let mut vt = std::mem::take(&mut storage.vt);
        vt.clear();
        vt.resize(n, NONE);
        let mut link = std::mem::take(&mut storage.link);
        link.clear();
        let mut m = Mesh2 {
            pts,
            tri,
            vt,
            free: Vec::new(),
            live: 0,
            last: 0,
            has_constraints: false,
            rng: 0x9e37_79b9,
            generation: 0,
            stack: Vec::new(),
            cavity: Vec::new(),
            boundary: Vec::new(),
            link,
            link_ghost: NONE,
            dirty: None,
        };
        // t0 = [a, b, c]; ghosts on the reversed edges: g0 on (c, b), g1 on (a, c), g2 on (b, a).
        let t0 = m.alloc([a, b, c]);
        let g0 = m.alloc([c, b, GHOST]);
        let g1 = m.alloc([a, c, GHOST]);
        let g2 = m.alloc([b, a, GHOST]);
        m.tri[t0 as usize].n = [g0, g1, g2];
        // Ghost [x, y, G]: edge 2 = (x, y) is the hull edge; edge 0 = (y, G); edge 1 = (G, x).
        m.tri[g0 as usize].n = [g2, g1, t0]; // (b,G) shared with g2=[b,a,G]'s edge 1 (G,b)
        m.tri[g1 as usize].n = [g0, g2, t0];
        m.tri[g2 as usize].n = [g1, g0, t0];
        m.vt[a as usize] = t0;
        m.vt[b as usize] = t0;
        m.vt[c as usize] = t0;
        m.last = t0;
        m
    }

    /// A mesh from finished parts: `tri` holds live slots and the free slots listed in `free`
    /// (`[DEAD; 3]`), without constraints, with marks no larger than `generation`; `vt[v]` is a
    /// live triangle incident to each vertex `v` or `NONE`; `last` is a live finite triangle.
    pub(crate) fn from_parts(
        pts: Vec<[f64; 2]>,
        tri: Vec<Tri>,
        vt: Vec<u32>,
        free: Vec<u32>,
        generation: u32,
        last: u32,
    ) -> Self {
        let live = tri.len() - free.len();
        Mesh2 {
            pts,
            tri,
            vt,
            free,
            live,
            last,
            has_constraints: false,
            rng: 0x9e37_79b9,
            generation,
            stack: Vec::new(),
            cavity: Vec::new(),
            boundary: Vec::new(),
            link: Vec::new(),
            link_ghost: NONE,
            dirty: None,
        }
    }

    /// The latest cavity-search generation (every mark is at most this).
    pub(crate) fn generation(&self) -> u32 {
        self.generation
    }

    /// The free slots.
    pub(crate) fn free_slots(&self) -> &[u32] {
        &self.free
    }

    #[inline]
    fn touch(&mut self, t: u32) {
        if let Some(d) = self.dirty.as_mut() {
            d.push(t);
        }
    }

    pub(crate) fn alloc(&mut self, v: [u32; 3]) -> u32 {
        let t = self.alloc_untracked(v);
        self.touch(t);
        t
    }

    fn alloc_untracked(&mut self, v: [u32; 3]) -> u32 {
        self.live += 1;
        let slot = Tri {
            v,
            n: [NONE; 3],
            mark: 0,
            c: 0,
        };
        if let Some(t) = self.free.pop() {
            self.tri[t as usize] = slot;
            t
        } else {
            self.tri.push(slot);
            (self.tri.len() - 1) as u32
        }
    }

    pub(crate) fn release(&mut self, t: u32) {
        self.touch(t);
        self.tri[t as usize].v = [DEAD; 3];
        self.live -= 1;
        self.free.push(t);
    }

    /// Number of triangle slots, live or free.
    pub(crate) fn slots(&self) -> usize {
        self.tri.len()
    }

    /// Live finite triangle slots, ascending.
    pub(crate) fn finite_triangles(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.tri.len() as u32).filter(move |&t| self.is_alive(t) && !self.is_ghost(t))
    }

    /// Whether slot `t` holds a live triangle.
    #[inline]
    pub(crate) fn is_alive(&self, t: u32) -> bool {
        self.tri[t as usize].v[0] != DEAD
    }

    /// Whether live triangle `t` is a ghost.
    #[inline]
    pub(crate) fn is_ghost(&self, t: u32) -> bool {
        self.tri[t as usize].v[2] == GHOST
    }

    /// Position of vertex `v` in triangle `t`.
    #[inline]
    pub(crate) fn index_of(&self, t: u32, v: u32) -> usize {
        let tv = &self.tri[t as usize].v;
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
        let tn = &self.tri[t as usize].n;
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
        if (hint as usize) < self.tri.len() && self.is_alive(hint) {
            return hint;
        }
        if (self.last as usize) < self.tri.len() && self.is_alive(self.last) {
            return self.last;
        }
        (0..self.tri.len() as u32)
            .find(|&t| self.is_alive(t))
            .unwrap_or(0)
    }

    /// Remembering stochastic walk (Devillers, Pion and Teillaud, "Walking in a triangulation",
    /// 2002) from `hint` towards `p`. Terminates on any triangulation, constrained or not.
    pub(crate) fn walk(&mut self, p: &[f64; 2], hint: u32) -> Walk {
        let mut t = self.start(hint);
        if self.is_ghost(t) {
            t = self.tri[t as usize].n[2];
        }
        let mut came_from = NONE;
        loop {
            let v = self.tri[t as usize].v;
            let r = self.random3();
            let mut moved = false;
            for i in 0..3 {
                let k = (r + i) % 3;
                let nb = self.tri[t as usize].n[k];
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
        let v = self.tri[t as usize].v;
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
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            self.tri.iter_mut().for_each(|t| t.mark = 0);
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
                for &v in &self.tri[t as usize].v {
                    if self.pts[v as usize] == p {
                        return Inserted::Duplicate(v);
                    }
                }
                t
            }
            Walk::Outside(t) => t,
        };
        if self.has_constraints {
            // With constraints a conflict region grown across unconstrained edges need not be
            // star-shaped from p (it can wrap around a constraint's end), so split the containing
            // triangle (or edge) and restore the constrained Delaunay property by flips instead.
            self.insert_from_seed(i, seed, Cavity::Minimal);
            let opposite: Vec<(u32, u32)> = self.boundary.iter().map(|b| (b.u, b.w)).collect();
            self.legalize(opposite);
        } else {
            self.insert_from_seed(i, seed, Cavity::Delaunay);
        }
        Inserted::New
    }

    /// Bowyer–Watson insertion of point `i`, whose cavity contains triangle `seed`.
    pub(crate) fn insert_from_seed(&mut self, i: u32, seed: u32, rule: Cavity) {
        let p = self.pts[i as usize];
        let g = self.next_generation();
        self.cavity.clear();
        self.boundary.clear();
        self.stack.clear();
        self.tri[seed as usize].mark = g;
        self.stack.push(seed);
        let mut any_constrained = false;
        while let Some(t) = self.stack.pop() {
            self.cavity.push(t);
            let Tri { v, n, c, .. } = self.tri[t as usize];
            any_constrained |= c != 0;
            for k in 0..3 {
                let nb = n[k];
                if self.tri[nb as usize].mark == g {
                    continue;
                }
                let constrained = c & (1 << k) != 0;
                let (u, w) = (v[next(k)], v[prev(k)]);
                let on_edge = || {
                    u != GHOST
                        && w != GHOST
                        && orient2d(&self.pts[u as usize], &self.pts[w as usize], &p) == 0.0
                        && strictly_between(&self.pts[u as usize], &self.pts[w as usize], &p)
                };
                let grow = match rule {
                    // Cross a constrained edge only if p lies on it (the edge is then split).
                    _ if constrained => on_edge(),
                    Cavity::Delaunay => self.in_conflict(nb, &p),
                    // The containing triangle, the one across an edge p lies on, and for a point
                    // outside the hull the ghosts whose hull edges it sees.
                    Cavity::Minimal => {
                        if v[2] == GHOST {
                            self.is_ghost(nb) && self.in_conflict(nb, &p)
                        } else {
                            on_edge()
                        }
                    }
                };
                if grow {
                    self.tri[nb as usize].mark = g;
                    self.stack.push(nb);
                } else {
                    let back = self.neighbor_index(nb, t) as u8;
                    self.boundary.push(Boundary {
                        u,
                        w,
                        outside: nb,
                        back,
                        constrained,
                        new: NONE,
                        pos_u: 0,
                        pos_w: 0,
                    });
                }
            }
        }
        // Constrained edges that p splits: remembered as vertex pairs so the halves can be marked.
        let mut split: [(u32, u32); 2] = [(NONE, NONE); 2];
        let mut n_split = 0;
        if any_constrained {
            for &t in &self.cavity {
                let Tri { v, n, c, .. } = self.tri[t as usize];
                for k in 0..3 {
                    if c & (1 << k) != 0 && self.tri[n[k] as usize].mark == g && n_split < 2 {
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
        // The per-vertex link scratch is sized on first use (finished meshes do not carry it).
        if self.link.len() < self.pts.len() {
            self.link.resize(self.pts.len(), NONE);
        }
        // One new triangle per boundary edge (u, w): [u, w, p], rotated to keep a ghost last.
        for bi in 0..self.boundary.len() {
            let b = self.boundary[bi];
            let (tri, opp, pos_u, pos_w) = if b.u == GHOST {
                ([b.w, i, GHOST], 1, 2, 0)
            } else if b.w == GHOST {
                ([i, b.u, GHOST], 0, 1, 2)
            } else {
                ([b.u, b.w, i], 2, 0, 1)
            };
            let nt = self.alloc(tri);
            let slot = &mut self.tri[nt as usize];
            slot.n[opp] = b.outside;
            if b.constrained {
                slot.c |= 1 << opp;
            }
            self.tri[b.outside as usize].n[b.back as usize] = nt;
            let e = &mut self.boundary[bi];
            e.new = nt;
            e.pos_u = pos_u;
            e.pos_w = pos_w;
            if b.u == GHOST {
                self.link_ghost = bi as u32;
            } else {
                self.link[b.u as usize] = bi as u32;
                self.vt[b.u as usize] = nt;
            }
        }
        // Link consecutive new triangles: [u, w, p] meets the one built on (w, x) along (w, p),
        // which is opposite u in the first and opposite x (its own `w` end) in the second.
        for bi in 0..self.boundary.len() {
            let b = self.boundary[bi];
            let next_bi = if b.w == GHOST {
                self.link_ghost
            } else {
                self.link[b.w as usize]
            };
            let nb = self.boundary[next_bi as usize];
            self.tri[b.new as usize].n[b.pos_u as usize] = nb.new;
            self.tri[nb.new as usize].n[nb.pos_w as usize] = b.new;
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
            if self.tri[t as usize].v[next(ka)] == b {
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
        self.mark_edge(t, k);
        true
    }

    /// Marks edge `k` of triangle `t` constrained on both sides.
    pub(crate) fn mark_edge(&mut self, t: u32, k: usize) {
        self.has_constraints = true;
        self.tri[t as usize].c |= 1 << k;
        let nb = self.tri[t as usize].n[k];
        let kn = self.neighbor_index(nb, t);
        self.tri[nb as usize].c |= 1 << kn;
        self.touch(t);
        self.touch(nb);
    }

    /// Clears the constraint on edge `k` of triangle `t`, on both sides.
    pub(crate) fn unmark_edge(&mut self, t: u32, k: usize) {
        self.tri[t as usize].c &= !(1 << k);
        let nb = self.tri[t as usize].n[k];
        let kn = self.neighbor_index(nb, t);
        self.tri[nb as usize].c &= !(1 << kn);
        self.touch(t);
        self.touch(nb);
    }

    /// Replaces the two triangles on either side of the edge `k` of `t` by the two triangles on the
    /// other diagonal of their quadrilateral. The caller guarantees the quadrilateral is convex.
    /// Returns the two new triangles, the first containing the old `tv[t][k]`.
    pub(crate) fn flip(&mut self, t: u32, k: usize) -> (u32, u32) {
        let u = self.tri[t as usize].n[k];
        let ku = self.neighbor_index(u, t);
        let tv = self.tri[t as usize].v;
        let uv = self.tri[u as usize].v;
        let (a, b, c) = (tv[k], tv[next(k)], tv[prev(k)]); // t = [a, b, c], edge (b, c)
        let d = uv[ku]; // u = [d, c, b]
        let n_ab = self.tri[t as usize].n[prev(k)]; // across (a, b)
        let n_ca = self.tri[t as usize].n[next(k)]; // across (c, a)
        let n_bd = self.tri[u as usize].n[next(ku)]; // across (b, d)
        let n_dc = self.tri[u as usize].n[prev(ku)]; // across (d, c)
        let c_ab = self.tri[t as usize].c >> prev(k) & 1;
        let c_ca = self.tri[t as usize].c >> next(k) & 1;
        let c_bd = self.tri[u as usize].c >> next(ku) & 1;
        let c_dc = self.tri[u as usize].c >> prev(ku) & 1;
        self.touch(t);
        self.touch(u);
        // New t = [a, b, d], new u = [a, d, c].
        self.tri[t as usize].v = [a, b, d];
        self.tri[t as usize].n = [n_bd, u, n_ab];
        self.tri[t as usize].c = c_bd | (c_ab << 2);
        self.tri[u as usize].v = [a, d, c];
        self.tri[u as usize].n = [n_dc, n_ca, t];
        self.tri[u as usize].c = c_dc | (c_ca << 1);
        // Outer neighbours that changed sides.
        let kb = self.neighbor_index(n_bd, u);
        self.tri[n_bd as usize].n[kb] = t;
        let kc = self.neighbor_index(n_ca, t);
        self.tri[n_ca as usize].n[kc] = u;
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
        if self.tri[t as usize].c & (1 << k) != 0 {
            return true;
        }
        let u = self.tri[t as usize].n[k];
        if self.is_ghost(u) || self.is_ghost(t) {
            return true;
        }
        let ku = self.neighbor_index(u, t);
        let d = self.tri[u as usize].v[ku];
        let v = self.tri[t as usize].v;
        incircle_sos(
            self.point(v[0]),
            self.point(v[1]),
            self.point(v[2]),
            self.point(d),
        ) < 0
    }

    /// Checks the mesh's combinatorial invariants (for tests and debugging): live neighbours that
    /// point back across the same edge, constraint bits equal on both sides, ghosts only in
    /// position 2, and a vertex-to-triangle map that points at live triangles holding the vertex.
    #[cfg(test)]
    pub(crate) fn check(&self) -> Result<(), String> {
        for t in 0..self.tri.len() as u32 {
            if !self.is_alive(t) {
                continue;
            }
            let tr = self.tri[t as usize];
            if tr.v[0] == GHOST || tr.v[1] == GHOST {
                return Err(format!("ghost vertex out of place in {t}: {:?}", tr.v));
            }
            for k in 0..3 {
                let nb = tr.n[k];
                if nb as usize >= self.tri.len() || !self.is_alive(nb) {
                    return Err(format!("triangle {t} edge {k}: dead neighbour {nb}"));
                }
                let Some(kn) = (0..3).find(|&j| self.tri[nb as usize].n[j] == t) else {
                    return Err(format!("neighbour {nb} of {t} does not point back"));
                };
                let (u, w) = (tr.v[next(k)], tr.v[prev(k)]);
                let nv = self.tri[nb as usize].v;
                if nv[next(kn)] != w || nv[prev(kn)] != u {
                    return Err(format!(
                        "{t} {:?} and {nb} {nv:?} disagree on edge {k}",
                        tr.v
                    ));
                }
                if (tr.c >> k & 1) != (self.tri[nb as usize].c >> kn & 1) {
                    return Err(format!("constraint bit differs across {t}/{nb}"));
                }
            }
            if tr.v[2] != GHOST {
                let [a, b, c] = tr.v.map(|v| &self.pts[v as usize]);
                if orient2d(a, b, c) <= 0.0 {
                    return Err(format!("triangle {t} {:?} not ccw", tr.v));
                }
            }
        }
        for (v, &t) in self.vt.iter().enumerate() {
            if t == NONE {
                continue;
            }
            if !self.is_alive(t) || !self.tri[t as usize].v.contains(&(v as u32)) {
                return Err(format!("vt[{v}] = {t} is stale"));
            }
        }
        Ok(())
    }

    /// Takes the points and triangle slots, dropping everything else.
    pub(crate) fn into_parts(self) -> (Vec<[f64; 2]>, Vec<Tri>, Vec<u32>) {
        (self.pts, self.tri, self.vt)
    }

    /// Restores the (constrained) Delaunay property by Lawson flips, starting from the edges
    /// given as vertex pairs. Constrained and hull edges are never flipped.
    pub(crate) fn legalize(&mut self, mut stack: Vec<(u32, u32)>) {
        while let Some((a, b)) = stack.pop() {
            // Hull edges (to the ghost vertex, as a point inserted beyond the hull leaves on its
            // cavity boundary) are never flipped.
            if a == GHOST || b == GHOST {
                continue;
            }
            let Some((t, k)) = self.find_edge(a, b) else {
                continue;
            };
            if self.is_ghost(t) || self.is_locally_delaunay(t, k) {
                continue;
            }
            let tv = self.tri[t as usize].v;
            let (x, p, q) = (tv[k], tv[next(k)], tv[prev(k)]);
            let u = self.tri[t as usize].n[k];
            let d = self.tri[u as usize].v[self.neighbor_index(u, t)];
            self.flip(t, k);
            stack.extend([(x, p), (p, d), (d, q), (q, x)]);
        }
    }

    /// Walks from vertex `a` towards vertex `b`, returning the finite triangles crossed (in
    /// order) and what stopped the walk: a vertex on the open segment (or `b` itself), a vertex
    /// for which `on_input` holds, or a constrained edge crossing the segment.
    pub(crate) fn walk_segment(
        &self,
        a: u32,
        b: u32,
        on_input: impl Fn(u32) -> bool,
    ) -> (Vec<u32>, Obstruction) {
        let m = self;
        let pa = m.pts[a as usize];
        let pb = m.pts[b as usize];
        // Find the triangle around a whose wedge the segment leaves through.
        let mut start = None;
        for t in m.star(a) {
            if m.is_ghost(t) {
                continue;
            }
            let k = m.index_of(t, a);
            let tv = m.tri[t as usize].v;
            let (u, w) = (tv[next(k)], tv[prev(k)]);
            let (pu, pw) = (m.pts[u as usize], m.pts[w as usize]);
            let ou = orient2d(&pa, &pb, &pu);
            let ow = orient2d(&pa, &pb, &pw);
            if (ou == 0.0 && strictly_between(&pa, &pb, &pu)) || u == b {
                return (Vec::new(), Obstruction::Vertex(u));
            }
            if (ow == 0.0 && strictly_between(&pa, &pb, &pw)) || w == b {
                return (Vec::new(), Obstruction::Vertex(w));
            }
            for x in [u, w] {
                if on_input(x) {
                    return (Vec::new(), Obstruction::OnInput(x));
                }
            }
            // u right of a→b and w left of it: the segment crosses edge (u, w).
            if ou < 0.0 && ow > 0.0 {
                start = Some((t, k));
                break;
            }
        }
        let Some((mut t, mut k)) = start else {
            // Cannot happen in a valid mesh (b is inside the hull).
            return (Vec::new(), Obstruction::Stuck);
        };
        let mut crossed = Vec::new();
        loop {
            crossed.push(t);
            let tv = m.tri[t as usize].v;
            // Edge k = (u, w) with u right of a→b, w left.
            let (u, w) = (tv[next(k)], tv[prev(k)]);
            if m.tri[t as usize].c & (1 << k) != 0 {
                crossed.pop();
                return (crossed, Obstruction::Constraint(u, w));
            }
            let nb = m.tri[t as usize].n[k];
            if nb == NONE || m.is_ghost(nb) {
                // Cannot happen for b inside the hull.
                return (crossed, Obstruction::Stuck);
            }
            let kn = m.neighbor_index(nb, t);
            let v = m.tri[nb as usize].v[kn];
            if v == b {
                crossed.push(nb);
                return (crossed, Obstruction::Vertex(b));
            }
            let pv = m.pts[v as usize];
            let o = orient2d(&pa, &pb, &pv);
            if o == 0.0 {
                crossed.push(nb);
                return (crossed, Obstruction::Vertex(v));
            }
            if on_input(v) {
                return (crossed, Obstruction::OnInput(v));
            }
            // nb = [v, w, u] in ccw order starting at v: edges (v,w) opposite u, (u,v) opposite w.
            t = nb;
            k = if o > 0.0 {
                // v left: the segment leaves through (u, v), opposite w.
                m.index_of(nb, w)
            } else {
                // v right: leaves through (v, w), opposite u.
                m.index_of(nb, u)
            };
        }
    }

    /// Removes vertex `v`, which must have no constrained edge, and fills its star with the
    /// (constrained) Delaunay triangulation of the star's polygon: convex ears whose circumcircle
    /// holds no other polygon vertex (under the same perturbation as insertion) are cut off one
    /// by one, then Lawson flips restore the property across the polygon's edges. A vertex on a
    /// hull edge (collinear with its hull neighbours) can be removed; a hull corner cannot.
    pub(crate) fn remove_vertex(&mut self, v: u32) -> Result<(), RemoveVertex> {
        if v as usize >= self.vt.len() || self.vt[v as usize] == NONE {
            return Err(RemoveVertex::NotAVertex);
        }
        let star: Vec<u32> = self.star(v).collect();
        // Link vertices in counter-clockwise order, the outer neighbour and constraint bit of
        // each link edge.
        let mut link = Vec::with_capacity(star.len());
        let mut outer = Vec::with_capacity(star.len());
        for &t in &star {
            let k = self.index_of(t, v);
            let tr = self.tri[t as usize];
            if tr.c & ((1 << next(k)) | (1 << prev(k))) != 0 {
                return Err(RemoveVertex::Constrained);
            }
            link.push(tr.v[next(k)]);
            outer.push((tr.n[k], tr.c >> k & 1 == 1));
        }
        let ghost_at = link.iter().position(|&x| x == GHOST);
        if let Some(g) = ghost_at {
            // Rotate so the ghost is last: link = [x0 .. x(m-1), GHOST].
            let shift = (g + 1) % link.len();
            link.rotate_left(shift);
            outer.rotate_left(shift);
            let m = link.len() - 1;
            if m < 2 {
                return Err(RemoveVertex::HullCorner);
            }
            let (x0, xl) = (link[0], link[m - 1]);
            if orient2d(self.point(x0), self.point(v), self.point(xl)) != 0.0 {
                return Err(RemoveVertex::HullCorner);
            }
        }
        let polygon: Vec<u32> = match ghost_at {
            Some(_) => link[..link.len() - 1].to_vec(),
            None => link.clone(),
        };
        let mut new_tris = self.ear_triangulation(&polygon);
        // The hull case: outer[m-1] is beyond (x(m-1), G) and outer[m] beyond (G, x0).
        let mut ghost_outer = None;
        if ghost_at.is_some() {
            let m = link.len() - 1;
            new_tris.push([link[0], link[m - 1], GHOST]);
            ghost_outer = Some((outer[m - 1].0, outer[m].0));
        }
        for &t in &star {
            self.release(t);
        }
        let ids: Vec<u32> = new_tris.iter().map(|&t| self.alloc(t)).collect();
        // Directed edge -> (triangle, edge index) of the new triangles.
        let mut edges: Vec<((u32, u32), u32, usize)> = Vec::with_capacity(3 * ids.len());
        for (&t, tri) in ids.iter().zip(&new_tris) {
            for k in 0..3 {
                edges.push(((tri[next(k)], tri[prev(k)]), t, k));
            }
        }
        edges.sort_unstable();
        let find = |e: (u32, u32)| -> Option<(u32, usize)> {
            edges
                .binary_search_by(|probe| probe.0.cmp(&e))
                .ok()
                .map(|i| (edges[i].1, edges[i].2))
        };
        for &(e, t, k) in &edges {
            if let Some((u, _)) = find((e.1, e.0)) {
                self.tri[t as usize].n[k] = u;
            }
        }
        // Link edges of the polygon to the outside.
        let m = polygon.len();
        for i in 0..m {
            let (x, y) = (polygon[i], polygon[(i + 1) % m]);
            if ghost_at.is_some() && i == m - 1 {
                break; // (x(m-1), x0) is the new hull edge, handled with the ghost
            }
            let (nb, constrained) = outer[i];
            let Some((t, k)) = find((x, y)) else {
                continue;
            };
            self.tri[t as usize].n[k] = nb;
            if constrained {
                self.tri[t as usize].c |= 1 << k;
            }
            let nv = self.tri[nb as usize].v;
            if let Some(kn) = (0..3).find(|&j| nv[next(j)] == y && nv[prev(j)] == x) {
                self.tri[nb as usize].n[kn] = t;
            }
        }
        if let Some((after, before)) = ghost_outer {
            let g = ids[ids.len() - 1];
            let (x0, xl) = (polygon[0], polygon[m - 1]);
            // Ghost [x0, xl, G]: edge 0 = (xl, G) faces `after`, edge 1 = (G, x0) faces `before`.
            self.tri[g as usize].n[0] = after;
            self.tri[g as usize].n[1] = before;
            for (nb, a, b) in [(after, GHOST, xl), (before, x0, GHOST)] {
                let nv = self.tri[nb as usize].v;
                if let Some(kn) = (0..3).find(|&j| nv[next(j)] == a && nv[prev(j)] == b) {
                    self.tri[nb as usize].n[kn] = g;
                }
            }
            // Its hull edge (x0, xl) faces the finite triangle having (xl, x0).
            if let Some((t, k)) = find((xl, x0)) {
                self.tri[g as usize].n[2] = t;
                self.tri[t as usize].n[k] = g;
            }
        }
        for (&t, tri) in ids.iter().zip(&new_tris) {
            for &x in tri {
                if x != GHOST {
                    self.vt[x as usize] = t;
                }
            }
        }
        self.vt[v as usize] = NONE;
        if self.last as usize >= self.tri.len() || !self.is_alive(self.last) {
            self.last = ids[0];
        }
        // Restore the constrained Delaunay property around the new triangles.
        let mut stack = Vec::new();
        for tri in &new_tris {
            for k in 0..3 {
                let (a, b) = (tri[next(k)], tri[prev(k)]);
                if a != GHOST && b != GHOST {
                    stack.push((a, b));
                }
            }
        }
        self.legalize(stack);
        Ok(())
    }

    /// Triangulates a simple counter-clockwise polygon (the star of a removed vertex) by cutting
    /// convex ears whose circumcircle holds no other polygon vertex; if none qualifies (it always
    /// does for the star of a Delaunay vertex), any ear with no vertex inside it.
    fn ear_triangulation(&self, polygon: &[u32]) -> Vec<[u32; 3]> {
        let mut p: Vec<u32> = polygon.to_vec();
        let mut out = Vec::with_capacity(p.len().saturating_sub(2));
        while p.len() > 3 {
            let n = p.len();
            let ear = |i: usize, strict: bool| -> bool {
                let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
                let (pa, pb, pc) = (self.point(a), self.point(b), self.point(c));
                if orient2d(pa, pb, pc) <= 0.0 {
                    return false;
                }
                p.iter().all(|&x| {
                    if x == a || x == b || x == c {
                        return true;
                    }
                    let px = self.point(x);
                    if strict {
                        incircle_sos(pa, pb, pc, px) < 0
                    } else {
                        !(orient2d(pa, pb, px) >= 0.0
                            && orient2d(pb, pc, px) >= 0.0
                            && orient2d(pc, pa, px) >= 0.0)
                    }
                })
            };
            let i = (0..n)
                .find(|&i| ear(i, true))
                .or_else(|| (0..n).find(|&i| ear(i, false)))
                .unwrap_or(0);
            out.push([p[(i + n - 1) % n], p[i], p[(i + 1) % n]]);
            p.remove(i);
        }
        if p.len() == 3 {
            out.push([p[0], p[1], p[2]]);
        }
        out
    }

    /// Removes the last point added by [`Self::push_point`] (which must not be a vertex).
    pub(crate) fn pop_point(&mut self) {
        self.pts.pop();
        self.vt.pop();
        self.link.truncate(self.pts.len());
    }

    /// Appends a point that is not yet a vertex, returning its id.
    pub(crate) fn push_point(&mut self, p: [f64; 2]) -> u32 {
        self.pts.push(p);
        self.vt.push(NONE);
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
        let nb = self.mesh.tri[t as usize].n[next(k)];
        self.current = nb;
        if nb == self.start || nb == NONE {
            self.done = true;
        }
        Some(t)
    }
}

/// What the walk along a segment found first.
pub(crate) enum Obstruction {
    /// The segment reaches vertex `v` (its end, or a vertex exactly on it).
    Vertex(u32),
    /// A vertex lies exactly on the input segment but not on the (bent) piece.
    OnInput(u32),
    /// The segment crosses constrained edge `(u, w)` in its interior.
    Constraint(u32, u32),
    /// The walk left the triangulation (only on a corrupted mesh).
    Stuck,
}
