//! The finished 2D triangulation: compact arrays, point location and the invariant checker.

use num_bigint::BigInt;
use num_traits::Zero;

use crate::Error;
use rayon::prelude::*;

use crate::mesh2::{DEAD, GHOST, Inserted, Mesh2, NONE, Storage, Tri, next, prev};
use crate::order::insertion_order_2d;
use crate::predicates::{incircle_sos, orient2d};

/// Marks a missing neighbour (across a convex-hull edge).
pub const NO_NEIGHBOR: u32 = u32::MAX;

/// A Delaunay (or constrained Delaunay) triangulation of a 2D point set.
///
/// Triangles are counter-clockwise triples of point indices. Edge `k` of triangle `t` is the edge
/// opposite its vertex `k`, and `neighbors()[t][k]` is the triangle across it, or
/// [`NO_NEIGHBOR`] on the convex hull:
///
/// ```text
///            v2
///           /  \
///      e1  /    \  e0        e0 = (v1, v2), e1 = (v2, v0), e2 = (v0, v1)
///         /  t   \
///       v0 ------ v1
///            e2
/// ```
#[derive(Debug, Clone)]
pub struct Triangulation2 {
    pub(crate) points: Vec<[f64; 2]>,
    pub(crate) representative: Vec<u32>,
    pub(crate) triangles: Vec<[u32; 3]>,
    pub(crate) neighbors: Vec<[u32; 3]>,
    pub(crate) vertex_triangle: Vec<u32>,
    pub(crate) hull: Vec<u32>,
    pub(crate) constrained: Vec<u8>,
}

/// Where a point lies relative to a [`Triangulation2`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location2 {
    /// Strictly inside a triangle.
    Triangle(u32),
    /// On the relative interior of edge `edge` of `triangle`.
    Edge {
        /// A triangle having the edge.
        triangle: u32,
        /// The edge's index in that triangle (the vertex it is opposite).
        edge: u8,
    },
    /// On a vertex (the point index of the vertex).
    Vertex {
        /// The vertex.
        vertex: u32,
        /// A triangle incident to it.
        triangle: u32,
    },
    /// Outside the convex hull, beyond hull edge `edge` of `triangle`.
    Outside {
        /// A hull triangle.
        triangle: u32,
        /// Its hull edge that separates it from the point.
        edge: u8,
    },
}

/// A violated invariant found by [`Triangulation2::validate`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid triangulation: {0}")]
pub struct ValidationError(pub String);

/// Delaunay triangulation of `points`.
///
/// Ties between cocircular points are broken by symbolic perturbation (see
/// [`crate::predicates`]), so the result is unique and independent of input order. Duplicate
/// points are merged (see [`Triangulation2::representative`]).
///
/// # Errors
///
/// [`Error::NonFinite`] or [`Error::OutOfRange`] for an unusable coordinate,
/// [`Error::TooFewPoints`] for fewer than 3 distinct points, [`Error::Degenerate`] when all points
/// are collinear.
///
/// # Example
///
/// ```
/// let grid: Vec<[f64; 2]> = (0..10)
///     .flat_map(|i| (0..10).map(move |j| [i as f64, j as f64]))
///     .collect();
/// let t = finer_triangulate::delaunay_2d(&grid)?;
/// assert_eq!(t.triangles().len(), 2 * 9 * 9);
/// t.validate()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn delaunay_2d(points: &[[f64; 2]]) -> Result<Triangulation2, Error> {
    Ok(Triangulation2::from_built(build_mesh(points)?))
}

/// A mesh built from input points, with the maps between its vertex ids and input indices.
///
/// The mesh numbers vertices in insertion order (so that vertices close in space are close in
/// memory); `to_input[k]` is the input index of mesh vertex `k`.
pub(crate) struct Built {
    pub(crate) mesh: Mesh2,
    /// Input index → input index of the point standing for it.
    pub(crate) representative: Vec<u32>,
    /// Mesh vertex id → input index.
    pub(crate) to_input: Vec<u32>,
}

/// Inputs at least this large are triangulated in parallel strips (see [`crate::dc2`]).
const PARALLEL_MIN_POINTS: usize = 200_000;

/// Builds the mutable mesh of `points`: in parallel strips for large inputs when rayon has more
/// than one thread, else (or if the strips do not work out) sequentially. Both give the same
/// triangulation, the unique perturbed Delaunay one.
pub(crate) fn build_mesh(points: &[[f64; 2]]) -> Result<Built, Error> {
    crate::check_points(points)?;
    let threads = rayon::current_num_threads();
    if points.len() >= PARALLEL_MIN_POINTS
        && threads > 1
        && let Some(built) = crate::dc2::build_parallel(points, threads)
    {
        return Ok(built);
    }
    build_sequential(points)
}

/// Builds the mesh of `points` (already checked) by incremental insertion on one thread.
pub(crate) fn build_sequential(points: &[[f64; 2]]) -> Result<Built, Error> {
    build_sequential_in(points, Storage::with_capacity(points.len()))
}

/// [`build_sequential`] with the mesh's arrays taken from `storage`.
pub(crate) fn build_sequential_in(
    points: &[[f64; 2]],
    mut storage: Storage,
) -> Result<Built, Error> {
    let order = insertion_order_2d(points);
    let mut to_input = std::mem::take(&mut storage.to_input);
    to_input.clear();
    to_input.extend_from_slice(&order);
    drop(order);
    let mut sorted = std::mem::take(&mut storage.pts);
    sorted.clear();
    sorted.extend(to_input.iter().map(|&i| points[i as usize]));
    let Some((a, b, c)) = initial_triangle(&sorted) else {
        return Err(degeneracy_error(points));
    };
    let mut mesh = Mesh2::new_in(sorted, a, b, c, &mut storage);
    let mut duplicates = Vec::new();
    for k in 0..points.len() as u32 {
        if k == a || k == b || k == c {
            continue;
        }
        if let Inserted::Duplicate(v) = mesh.insert(k) {
            // The vertex stands for the first occurrence in input order.
            if to_input[k as usize] < to_input[v as usize] {
                to_input.swap(k as usize, v as usize);
            }
            duplicates.push((k, v));
        }
    }
    let mut representative = std::mem::take(&mut storage.representative);
    representative.clear();
    representative.extend(0..points.len() as u32);
    for (k, v) in duplicates {
        representative[to_input[k as usize] as usize] = to_input[v as usize];
    }
    Ok(Built {
        mesh,
        representative,
        to_input,
    })
}

/// The error for a point set without a proper triangle: too few points, or all collinear.
fn degeneracy_error(points: &[[f64; 2]]) -> Error {
    let mut distinct: Vec<[u64; 2]> = points
        .iter()
        .map(|p| [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()])
        .collect();
    distinct.sort_unstable();
    distinct.dedup();
    let n = distinct.len();
    if n < 3 {
        Error::TooFewPoints {
            distinct: n,
            dim: 2,
            needed: 3,
        }
    } else {
        Error::Degenerate {
            distinct: n,
            dim: 2,
            what: "line",
        }
    }
}

/// Compact triangle ids from per-block masks of finite slots (see `Triangulation2::from_built`).
struct CompactIds<'a> {
    masks: &'a [u64],
    before: &'a [u32],
}

impl CompactIds<'_> {
    /// The compact id of slot `u`, or [`NO_NEIGHBOR`] if it is not a finite triangle.
    #[inline]
    fn get(&self, u: u32) -> u32 {
        let (b, i) = ((u >> 6) as usize, u & 63);
        let m = self.masks[b];
        if m >> i & 1 == 0 {
            NO_NEIGHBOR
        } else {
            self.before[b] + (m & ((1u64 << i) - 1)).count_ones()
        }
    }
}

/// Whether a slot holds a live finite triangle.
#[inline]
fn is_finite_slot(t: &Tri) -> bool {
    t.v[0] != DEAD && t.v[2] != GHOST
}

/// First counter-clockwise proper triangle of points in the given order, if any.
fn initial_triangle(points: &[[f64; 2]]) -> Option<(u32, u32, u32)> {
    let pa = points.first()?;
    let a = 0;
    let b = points.iter().position(|p| p != pa)? as u32;
    let pb = &points[b as usize];
    for (c, pc) in points.iter().enumerate() {
        let c = c as u32;
        let o = orient2d(pa, pb, pc);
        if o > 0.0 {
            return Some((a, b, c));
        }
        if o < 0.0 {
            return Some((a, c, b));
        }
    }
    None
}

impl Triangulation2 {
    /// Compacts a mesh: finite triangles only, neighbours across the hull become [`NO_NEIGHBOR`],
    /// vertex ids mapped back to input indices. The mesh's storage is released as soon as it has
    /// been read, and the large arrays are filled in parallel chunks.
    pub(crate) fn from_built(built: Built) -> Self {
        let Built {
            mesh,
            representative,
            to_input,
        } = built;
        let (pts, tri, vt) = mesh.into_parts();
        let slots = tri.len();
        // Compact ids without a per-slot map: a bit mask of the finite slots of each block of 64
        // and the number of finite slots before each block (small enough to stay in cache).
        let masks: Vec<u64> = tri
            .par_chunks(64)
            .map(|c| {
                c.iter()
                    .enumerate()
                    .fold(0u64, |m, (i, t)| m | (u64::from(is_finite_slot(t)) << i))
            })
            .collect();
        let mut before = Vec::with_capacity(masks.len());
        let mut acc = 0u32;
        for m in &masks {
            before.push(acc);
            acc += m.count_ones();
        }
        let nt = acc as usize;
        let compact = CompactIds {
            masks: &masks,
            before: &before,
        };
        // Slot chunks (whole blocks) and their finite-triangle counts, for the parallel fill.
        let chunk = (slots.div_ceil(64 * 64) * 64).max(1024);
        let counts: Vec<usize> = masks
            .chunks(chunk / 64)
            .map(|c| c.iter().map(|m| m.count_ones() as usize).sum())
            .collect();
        let mut triangles = vec![[0u32; 3]; nt];
        let mut neighbors = vec![[0u32; 3]; nt];
        let mut constrained = vec![0u8; nt];
        {
            // Output slices matching the slot chunks.
            let mut parts = Vec::with_capacity(counts.len());
            let (mut tr, mut nb, mut cs) =
                (&mut triangles[..], &mut neighbors[..], &mut constrained[..]);
            for &c in &counts {
                let (a, rest_t) = tr.split_at_mut(c);
                let (b, rest_n) = nb.split_at_mut(c);
                let (d, rest_c) = cs.split_at_mut(c);
                parts.push((a, b, d));
                tr = rest_t;
                nb = rest_n;
                cs = rest_c;
            }
            parts
                .into_par_iter()
                .zip(tri.par_chunks(chunk))
                .for_each(|((tr, nb, cs), slots)| {
                    let finite = slots.iter().filter(|t| is_finite_slot(t));
                    for (((t, n), c), s) in tr
                        .iter_mut()
                        .zip(nb.iter_mut())
                        .zip(cs.iter_mut())
                        .zip(finite)
                    {
                        *t = s.v.map(|v| to_input[v as usize]);
                        *n = s.n.map(|u| compact.get(u));
                        *c = s.c;
                    }
                });
        }
        // Hull: follow ghost triangles. Ghost [a, b, G] has its neighbour ghost [b, c, G] across
        // edge 0, so this walks the hull clockwise; reverse for counter-clockwise.
        let mut hull = Vec::new();
        if let Some(g0) = (0..slots as u32).find(|&t| {
            let s = &tri[t as usize];
            s.v[0] != DEAD && s.v[2] == GHOST
        }) {
            let mut g = g0;
            loop {
                hull.push(to_input[tri[g as usize].v[0] as usize]);
                g = tri[g as usize].n[0];
                if g == g0 {
                    break;
                }
            }
            hull.reverse();
            if let Some(pos) = (0..hull.len()).min_by_key(|&i| hull[i]) {
                hull.rotate_left(pos);
            }
        }
        // A finite triangle at each mesh vertex: its `vt`, or for a ghost the finite triangle
        // across its hull edge (which has both of the ghost's finite vertices).
        let vt_compact: Vec<u32> = vt
            .par_iter()
            .map(|&t| {
                if t == NONE {
                    NO_NEIGHBOR
                } else if tri[t as usize].v[2] == GHOST {
                    compact.get(tri[t as usize].n[2])
                } else {
                    compact.get(t)
                }
            })
            .collect();
        drop(tri);
        drop(vt);
        let n = pts.len();
        let mut points = vec![[0.0; 2]; n];
        let mut vertex_triangle = vec![NO_NEIGHBOR; n];
        for (k, p) in pts.iter().enumerate() {
            let i = to_input[k] as usize;
            points[i] = *p;
            vertex_triangle[i] = vt_compact[k];
        }
        drop(pts);
        drop(vt_compact);
        let mut representative = representative;
        // Points added after the input (constraint crossings) stand for themselves.
        representative.extend(representative.len() as u32..n as u32);
        for i in 0..n {
            let r = representative[i] as usize;
            if r != i {
                vertex_triangle[i] = vertex_triangle[r];
            }
        }
        Triangulation2 {
            points,
            representative,
            triangles,
            neighbors,
            vertex_triangle,
            hull,
            constrained,
        }
    }

    /// All points: the input followed by any points the triangulation added (constraint crossings).
    pub fn points(&self) -> &[[f64; 2]] {
        &self.points
    }

    /// Counter-clockwise triangles as indices into [`points`](Self::points).
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Neighbour triples: `neighbors()[t][k]` is across edge `k` (opposite vertex `k`) of
    /// triangle `t`, or [`NO_NEIGHBOR`].
    pub fn neighbors(&self) -> &[[u32; 3]] {
        &self.neighbors
    }

    /// A triangle incident to the vertex that stands for point `i`.
    pub fn vertex_triangle(&self, i: u32) -> u32 {
        self.vertex_triangle[i as usize]
    }

    /// Convex hull vertices, counter-clockwise, starting from the smallest index. Points lying on
    /// a hull edge are hull vertices too.
    pub fn hull(&self) -> &[u32] {
        &self.hull
    }

    /// The index of the point that stands for input point `i`: `i` itself, or for a duplicate the
    /// first point in input order with the same coordinates.
    pub fn representative(&self, i: u32) -> u32 {
        self.representative[i as usize]
    }

    /// Input indices that were merged into another point, with the point they were merged into.
    pub fn duplicates(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.representative
            .iter()
            .enumerate()
            .filter(|(i, r)| *i as u32 != **r)
            .map(|(i, &r)| (i as u32, r))
    }

    /// Whether edge `k` of triangle `t` is a constrained edge.
    pub fn is_constrained(&self, t: u32, k: usize) -> bool {
        self.constrained[t as usize] & (1 << k) != 0
    }

    /// The three corner points of triangle `t`.
    pub fn triangle_points(&self, t: u32) -> [[f64; 2]; 3] {
        self.triangles[t as usize].map(|v| self.points[v as usize])
    }

    /// Locates `p` by a remembering stochastic walk from triangle `hint` (any value is accepted;
    /// an out-of-range hint starts from triangle 0).
    ///
    /// The walk visits O(√n) triangles for a random hint and O(1) from a nearby one.
    pub fn locate(&self, p: [f64; 2], hint: u32) -> Location2 {
        let n = self.triangles.len() as u32;
        let mut t = if hint < n { hint } else { 0 };
        let mut came_from = NO_NEIGHBOR;
        let mut rng = (p[0].to_bits() ^ p[1].to_bits().rotate_left(17)) as u32 | 1;
        loop {
            let v = self.triangles[t as usize];
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            let r = (rng % 3) as usize;
            let mut moved = false;
            for i in 0..3 {
                let k = (r + i) % 3;
                let nb = self.neighbors[t as usize][k];
                if nb == came_from && nb != NO_NEIGHBOR {
                    continue;
                }
                let a = &self.points[v[next(k)] as usize];
                let b = &self.points[v[prev(k)] as usize];
                if orient2d(a, b, &p) < 0.0 {
                    if nb == NO_NEIGHBOR {
                        return Location2::Outside {
                            triangle: t,
                            edge: k as u8,
                        };
                    }
                    came_from = t;
                    t = nb;
                    moved = true;
                    break;
                }
            }
            if !moved {
                return self.classify_inside(t, &p);
            }
        }
    }

    fn classify_inside(&self, t: u32, p: &[f64; 2]) -> Location2 {
        let v = self.triangles[t as usize];
        let mut zero_edges = [0usize; 3];
        let mut zeros = 0;
        for k in 0..3 {
            let a = &self.points[v[next(k)] as usize];
            let b = &self.points[v[prev(k)] as usize];
            if orient2d(a, b, p) == 0.0 {
                zero_edges[zeros] = k;
                zeros += 1;
            }
        }
        match zeros {
            0 => Location2::Triangle(t),
            1 => Location2::Edge {
                triangle: t,
                edge: zero_edges[0] as u8,
            },
            _ => {
                // On two edges: the vertex they share is the one neither is opposite.
                let k = 3 - zero_edges[0] - zero_edges[1];
                Location2::Vertex {
                    vertex: v[k],
                    triangle: t,
                }
            }
        }
    }

    /// Checks every invariant with exact predicates: positive orientation, symmetric neighbours,
    /// the (constrained) Delaunay property on every edge under the symbolic perturbation,
    /// a convex counter-clockwise hull, exact tiling of the hull (area), the Euler characteristic,
    /// and that every input point is a vertex or a duplicate of one.
    ///
    /// # Errors
    ///
    /// The first violated invariant, described.
    pub fn validate(&self) -> Result<(), ValidationError> {
        let fail = |s: String| Err(ValidationError(s));
        let np = self.points.len();
        let nt = self.triangles.len();
        if self.neighbors.len() != nt || self.constrained.len() != nt {
            return fail("array lengths differ".into());
        }
        let mut used = vec![false; np];
        for (t, tri) in self.triangles.iter().enumerate() {
            for &v in tri {
                if v as usize >= np {
                    return fail(format!("triangle {t} has vertex {v} out of range"));
                }
                used[v as usize] = true;
            }
            let [a, b, c] = tri.map(|v| &self.points[v as usize]);
            if orient2d(a, b, c) <= 0.0 {
                return fail(format!("triangle {t} {tri:?} is not counter-clockwise"));
            }
            for k in 0..3 {
                let nb = self.neighbors[t][k];
                let (u, w) = (tri[next(k)], tri[prev(k)]);
                if nb == NO_NEIGHBOR {
                    if self.is_constrained(t as u32, k) {
                        // A constrained hull edge is fine.
                    }
                    continue;
                }
                let Some(ntri) = self.triangles.get(nb as usize) else {
                    return fail(format!("triangle {t} has neighbour {nb} out of range"));
                };
                let Some(kn) = (0..3).find(|&j| self.neighbors[nb as usize][j] == t as u32) else {
                    return fail(format!("neighbour {nb} of {t} does not point back"));
                };
                if ntri[next(kn)] != w || ntri[prev(kn)] != u {
                    return fail(format!("triangles {t} and {nb} do not share edge {k}"));
                }
                if self.is_constrained(t as u32, k) != self.is_constrained(nb, kn) {
                    return fail(format!("edge {k} of {t} is constrained on one side only"));
                }
                if !self.is_constrained(t as u32, k) {
                    let d = &self.points[ntri[kn] as usize];
                    if incircle_sos(a, b, c, d) > 0 {
                        return fail(format!(
                            "edge {k} of triangle {t} is not (perturbed) Delaunay: vertex {} is \
                             inside the circumcircle",
                            ntri[kn]
                        ));
                    }
                }
            }
        }
        for (i, &r) in self.representative.iter().enumerate() {
            if r as usize == i {
                if !used[i] {
                    return fail(format!("point {i} is neither a vertex nor a duplicate"));
                }
            } else if r as usize >= np
                || self.representative[r as usize] != r
                || self.points[r as usize] != self.points[i]
            {
                return fail(format!("point {i} is marked a duplicate of {r}, wrongly"));
            }
        }
        for (i, &t) in self.vertex_triangle.iter().enumerate() {
            let r = self.representative[i];
            if t as usize >= nt || !self.triangles[t as usize].contains(&r) {
                return fail(format!("vertex_triangle of point {i} is wrong"));
            }
        }
        // Hull: convex and counter-clockwise, and made of exactly the NO_NEIGHBOR edges.
        let h = self.hull.len();
        if h < 3 {
            return fail("hull has fewer than 3 vertices".into());
        }
        for i in 0..h {
            let a = &self.points[self.hull[i] as usize];
            let b = &self.points[self.hull[(i + 1) % h] as usize];
            let c = &self.points[self.hull[(i + 2) % h] as usize];
            if orient2d(a, b, c) < 0.0 {
                return fail(format!("hull turns clockwise at position {}", (i + 1) % h));
            }
        }
        let boundary_edges = self
            .neighbors
            .iter()
            .flatten()
            .filter(|&&n| n == NO_NEIGHBOR)
            .count();
        if boundary_edges != h {
            return fail(format!(
                "{boundary_edges} boundary edges but {h} hull vertices"
            ));
        }
        // Euler: V - E + F = 1 for a triangulated disc.
        let v = used.iter().filter(|&&u| u).count() as i64;
        let e = ((3 * nt + h) / 2) as i64;
        if v - e + nt as i64 != 1 {
            return fail(format!(
                "Euler characteristic V - E + F = {} ≠ 1",
                v - e + nt as i64
            ));
        }
        // Exact tiling: the triangles' areas sum to the hull polygon's area.
        let scale = ExactScale::new(&self.points);
        let mut total = BigInt::zero();
        for tri in &self.triangles {
            total += scale.area2(tri[0], tri[1], tri[2]);
        }
        let mut hull_area = BigInt::zero();
        for i in 1..h - 1 {
            hull_area += scale.area2(self.hull[0], self.hull[i], self.hull[i + 1]);
        }
        if total != hull_area {
            return fail("triangle areas do not sum to the hull's area".into());
        }
        Ok(())
    }
}

/// Point coordinates as big integers under one power-of-two scale, for exact area sums.
struct ExactScale {
    coords: Vec<[BigInt; 2]>,
}

impl ExactScale {
    fn new(points: &[[f64; 2]]) -> Self {
        let min_exp = points
            .iter()
            .flatten()
            .filter(|x| **x != 0.0)
            .map(|&x| exponent_of(x))
            .min()
            .unwrap_or(0);
        let coords = points
            .iter()
            .map(|p| p.map(|x| to_scaled_int(x, min_exp)))
            .collect();
        ExactScale { coords }
    }

    fn area2(&self, a: u32, b: u32, c: u32) -> BigInt {
        let [ax, ay] = &self.coords[a as usize];
        let [bx, by] = &self.coords[b as usize];
        let [cx, cy] = &self.coords[c as usize];
        (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    }
}

fn mantissa_exponent(x: f64) -> (i64, i32) {
    let bits = x.to_bits();
    let sign: i64 = if bits >> 63 == 0 { 1 } else { -1 };
    let e = ((bits >> 52) & 0x7ff) as i32;
    let f = bits & 0x000f_ffff_ffff_ffff;
    if e == 0 {
        (sign * f as i64, -1074)
    } else {
        (sign * (f | 0x0010_0000_0000_0000) as i64, e - 1075)
    }
}

fn exponent_of(x: f64) -> i32 {
    mantissa_exponent(x).1
}

fn to_scaled_int(x: f64, min_exp: i32) -> BigInt {
    if x == 0.0 {
        return BigInt::zero();
    }
    let (m, e) = mantissa_exponent(x);
    BigInt::from(m) << ((e - min_exp) as usize)
}
