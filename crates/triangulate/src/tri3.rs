//! The finished 3D triangulation: compact arrays, point location and the invariant checker.

use num_bigint::BigInt;
use num_traits::Zero;

use crate::filter3::orient3d_sign;
use rayon::prelude::*;

use crate::mesh3::{DEAD, FACET_OUT, GHOST, Mesh3};
use crate::order::{brio_rounds, insertion_order_3d_with_keys};
use crate::par3::{PARALLEL_ROUND, insert_round, insert_sequentially};
use crate::predicates::{insphere_sos, orient2d, orient3d};
use crate::{Error, NO_NEIGHBOR, ValidationError};

/// A Delaunay tetrahedralization of a 3D point set.
///
/// Tetrahedra are positively oriented quadruples of point indices
/// (`orient3d(v0, v1, v2, v3) > 0`, see [`crate::predicates::orient3d`]). Facet `k` of
/// tetrahedron `t` is the facet opposite its vertex `k`, and `neighbors()[t][k]` is the
/// tetrahedron across it, or [`NO_NEIGHBOR`] on the convex hull:
///
/// ```text
///              v3
///             /|\          facet 0 = (v1, v2, v3)   facet 1 = (v0, v2, v3)
///            / | \         facet 2 = (v0, v1, v3)   facet 3 = (v0, v1, v2)
///          v0 -|- v2
///            \ | /         orient3d(v0, v1, v2, v3) > 0
///             \|/
///              v1
/// ```
#[derive(Debug, Clone)]
pub struct Triangulation3 {
    pub(crate) points: Vec<[f64; 3]>,
    pub(crate) representative: Vec<u32>,
    pub(crate) tetrahedra: Vec<[u32; 4]>,
    pub(crate) neighbors: Vec<[u32; 4]>,
    pub(crate) vertex_tetrahedron: Vec<u32>,
    pub(crate) hull: Vec<[u32; 3]>,
}

/// Where a point lies relative to a [`Triangulation3`] (or a [`crate::DelaunayMesh3`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location3 {
    /// Strictly inside a tetrahedron.
    Tetrahedron(u32),
    /// On the relative interior of facet `facet` of `tetrahedron`.
    Facet {
        /// A tetrahedron having the facet.
        tetrahedron: u32,
        /// The facet's index in that tetrahedron (the vertex position it is opposite).
        facet: u8,
    },
    /// On the relative interior of an edge of `tetrahedron`.
    Edge {
        /// A tetrahedron having the edge.
        tetrahedron: u32,
        /// The positions (in that tetrahedron) of the edge's two end points, increasing.
        edge: [u8; 2],
    },
    /// On a vertex (the point index of the vertex).
    Vertex {
        /// The vertex.
        vertex: u32,
        /// A tetrahedron incident to it.
        tetrahedron: u32,
    },
    /// Outside the convex hull, strictly beyond hull facet `facet` of `tetrahedron`.
    Outside {
        /// A tetrahedron on the hull.
        tetrahedron: u32,
        /// Its hull facet that separates it from the point.
        facet: u8,
    },
}

/// Delaunay tetrahedralization of `points`.
///
/// Ties between cospherical points are broken by symbolic perturbation (see
/// [`crate::predicates`]), so the result is unique and independent of input order. Duplicate
/// points are merged (see [`Triangulation3::representative`]). Points are inserted by
/// Bowyer–Watson in a biased randomized order along a Hilbert curve
/// ([`crate::order::insertion_order_3d`]).
///
/// # Errors
///
/// [`Error::NonFinite`] or [`Error::OutOfRange`] for an unusable coordinate,
/// [`Error::TooFewPoints`] for fewer than 4 distinct points, [`Error::Degenerate`] when all
/// points lie on one line or one plane, [`Error::TooManyPoints`] / [`Error::TooManySimplices`]
/// when indices would not fit 32 bits.
///
/// # Example
///
/// ```
/// let cube: Vec<[f64; 3]> = (0..8)
///     .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64])
///     .collect();
/// let t = finer_triangulate::delaunay_3d(&cube)?;
/// assert_eq!(t.hull().len(), 12);
/// t.validate()?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn delaunay_3d(points: &[[f64; 3]]) -> Result<Triangulation3, Error> {
    let built = build_mesh(points)?;
    Ok(Triangulation3::from_mesh(
        &built.mesh,
        Some(&built.order),
        points.to_vec(),
        &built.representative,
    ))
}

/// A mesh built from a point set, with vertex ids = positions in the insertion order.
pub(crate) struct Built {
    /// The mesh; its points are the input permuted into insertion order.
    pub(crate) mesh: Mesh3,
    /// `order[j]` is the input index of the mesh's vertex `j`.
    pub(crate) order: Vec<u32>,
    /// For each input index, the input index of the point standing for it.
    pub(crate) representative: Vec<u32>,
}

/// Builds the mutable mesh of `points`. The mesh works on the points permuted into insertion
/// order (so that the points of nearby tetrahedra are near in memory, which matters more than
/// anything else for speed); [`Built::order`] maps back. The vertex → tetrahedron map is not
/// maintained during the build.
///
/// Rounds of at least [`PARALLEL_ROUND`] points are inserted on two threads
/// ([`crate::par3`]).
pub(crate) fn build_mesh(points: &[[f64; 3]]) -> Result<Built, Error> {
    build_mesh_with(points, PARALLEL_ROUND)
}

/// Below this many points [`build_mesh_with`] runs on the calling thread only.
const SMALL_BUILD: usize = 1 << 12;

/// [`build_mesh`], inserting rounds of at least `parallel_round` points on two threads.
pub(crate) fn build_mesh_with(points: &[[f64; 3]], parallel_round: usize) -> Result<Built, Error> {
    crate::check_points(points)?;
    let (order, keys) = insertion_order_3d_with_keys(points);
    // Small sets (a removed vertex's link) stay on this thread: handing two tiny loops to the
    // pool cost more than the triangulation.
    let small = points.len() < SMALL_BUILD;
    let sorted: Vec<[f64; 3]> = if small {
        order.iter().map(|&i| points[i as usize]).collect()
    } else {
        order.par_iter().map(|&i| points[i as usize]).collect()
    };
    let [a, b, c, d] = initial_tetrahedron(points, &sorted)?;
    let mut representative: Vec<u32> = (0..points.len() as u32).collect();
    let mut mesh = Mesh3::new(sorted, a, b, c, d);
    mesh.set_track_vertices(false);
    // Keys in insertion order: each round's are sorted.
    let keys: Vec<u64> = if small {
        order.iter().map(|&i| keys[i as usize]).collect()
    } else {
        order.par_iter().map(|&i| keys[i as usize]).collect()
    };
    let skip = [a, b, c, d];
    for round in brio_rounds(order.len()) {
        let duplicates = if round.len() >= parallel_round {
            insert_round(&mut mesh, round, &keys, skip)?
        } else {
            let points = (round.start as u32..round.end as u32).filter(|i| !skip.contains(i));
            insert_sequentially(&mut mesh, points)?
        };
        for (i, v) in duplicates {
            representative[order[i as usize] as usize] = order[v as usize];
        }
    }
    Ok(Built {
        mesh,
        order,
        representative,
    })
}

/// Number of distinct points (by value; `-0.0` equals `0.0`).
fn distinct_count(points: &[[f64; 3]]) -> usize {
    let mut distinct: Vec<[u64; 3]> = points
        .iter()
        .map(|p| p.map(|x| (x + 0.0).to_bits()))
        .collect();
    distinct.sort_unstable();
    distinct.dedup();
    distinct.len()
}

/// Whether three points lie on one line (exact: all three coordinate projections collinear).
pub(crate) fn collinear(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3]) -> bool {
    let proj = |p: &[f64; 3], u: usize, v: usize| [p[u], p[v]];
    [(0, 1), (1, 2), (2, 0)]
        .iter()
        .all(|&(u, v)| orient2d(&proj(a, u, v), &proj(b, u, v), &proj(c, u, v)) == 0.0)
}

/// First positively oriented proper tetrahedron of `sorted` (the points in insertion order), as
/// positions in it, or the error saying why there is none.
fn initial_tetrahedron(points: &[[f64; 3]], sorted: &[[f64; 3]]) -> Result<[u32; 4], Error> {
    let too_few = || {
        let distinct = distinct_count(points);
        Error::TooFewPoints {
            distinct,
            dim: 3,
            needed: 4,
        }
    };
    let degenerate = |what: &'static str| {
        let distinct = distinct_count(points);
        if distinct < 4 {
            too_few()
        } else {
            Error::Degenerate {
                distinct,
                dim: 3,
                what,
            }
        }
    };
    let Some(pa) = sorted.first() else {
        return Err(too_few());
    };
    let a = 0u32;
    let Some(b) = sorted.iter().position(|p| p != pa) else {
        return Err(too_few());
    };
    let pb = &sorted[b];
    let Some(c) = sorted.iter().position(|p| !collinear(pa, pb, p)) else {
        return Err(degenerate("line"));
    };
    let pc = &sorted[c];
    let (b, c) = (b as u32, c as u32);
    for (d, pd) in sorted.iter().enumerate() {
        let d = d as u32;
        let o = orient3d(pa, pb, pc, pd);
        if o > 0.0 {
            return Ok([a, b, c, d]);
        }
        if o < 0.0 {
            return Ok([b, a, c, d]);
        }
    }
    Err(degenerate("plane"))
}

/// Slots per parallel task when compacting a mesh.
const COMPACT_CHUNK: usize = 1 << 16;

impl Triangulation3 {
    /// Compacts a mesh: finite tetrahedra only, neighbours across the hull become
    /// [`NO_NEIGHBOR`], ghosts become the hull facets. Vertex `v` of the mesh becomes
    /// `labels[v]` (or `v` without labels), and `points` and `representative` are given in the
    /// new labels.
    pub(crate) fn from_mesh(
        mesh: &Mesh3,
        labels: Option<&[u32]>,
        points: Vec<[f64; 3]>,
        representative: &[u32],
    ) -> Self {
        let relabel = |v: [u32; 4]| match labels {
            Some(l) => v.map(|x| if x == GHOST { GHOST } else { l[x as usize] }),
            None => v,
        };
        let slots = mesh.slots();
        // One pass over the slots, a chunk per task: each chunk's finite tetrahedra and ghosts.
        let per_chunk: Vec<(Vec<u32>, Vec<u32>)> = (0..slots.div_ceil(COMPACT_CHUNK))
            .into_par_iter()
            .map(|c| {
                let lo = c * COMPACT_CHUNK;
                let hi = (lo + COMPACT_CHUNK).min(slots);
                let (mut finite, mut ghosts) = (Vec::with_capacity(hi - lo), Vec::new());
                for t in lo as u32..hi as u32 {
                    let v = mesh.tets[t as usize].v();
                    if v[0] != DEAD {
                        if v[3] == GHOST {
                            ghosts.push(t);
                        } else {
                            finite.push(t);
                        }
                    }
                }
                (finite, ghosts)
            })
            .collect();
        // compact[slot] = the slot's finite tetrahedron's new id (new ids follow slot order).
        let offsets: Vec<usize> = per_chunk
            .iter()
            .scan(0, |total, (finite, _)| {
                let at = *total;
                *total += finite.len();
                Some(at)
            })
            .collect();
        let mut compact = vec![NO_NEIGHBOR; slots];
        compact
            .par_chunks_mut(COMPACT_CHUNK)
            .zip(&per_chunk)
            .zip(&offsets)
            .enumerate()
            .for_each(|(c, ((chunk, (finite, _)), &at))| {
                let lo = c * COMPACT_CHUNK;
                for (j, &t) in finite.iter().enumerate() {
                    chunk[t as usize - lo] = (at + j) as u32;
                }
            });
        let ids: Vec<u32> = per_chunk
            .par_iter()
            .flat_map_iter(|(finite, _)| finite.iter().copied())
            .collect();
        let (mut tetrahedra, mut neighbors) = (Vec::new(), Vec::new());
        ids.par_iter()
            .map(|&t| {
                let tet = &mesh.tets[t as usize];
                let n = tet.n().map(|u| compact[(u >> 2) as usize]);
                (relabel(tet.v()), n)
            })
            .unzip_into_vecs(&mut tetrahedra, &mut neighbors);
        drop(ids);
        drop(compact);
        let n = points.len();
        // vertex_tetrahedron[v] = the last tetrahedron with vertex v: last in each of a few
        // chunks in parallel, then the last chunk that has one.
        let parts = rayon::current_num_threads().clamp(1, 4);
        let chunk = tetrahedra.len().div_ceil(parts).max(COMPACT_CHUNK);
        let last_in_chunk: Vec<Vec<u32>> = tetrahedra
            .par_chunks(chunk)
            .enumerate()
            .map(|(c, tets)| {
                let mut last = vec![NO_NEIGHBOR; n];
                for (j, tet) in tets.iter().enumerate() {
                    for &v in tet {
                        last[v as usize] = (c * chunk + j) as u32;
                    }
                }
                last
            })
            .collect();
        let mut vertex_tetrahedron: Vec<u32> = (0..n)
            .into_par_iter()
            .with_min_len(COMPACT_CHUNK)
            .map(|v| {
                last_in_chunk
                    .iter()
                    .rev()
                    .map(|last| last[v])
                    .find(|&t| t != NO_NEIGHBOR)
                    .unwrap_or(NO_NEIGHBOR)
            })
            .collect();
        drop(last_in_chunk);
        let mut rep: Vec<u32> = (0..n as u32).collect();
        for (i, &r) in representative.iter().enumerate().take(n) {
            if (r as usize) < n {
                rep[i] = r;
            } else if r == NO_NEIGHBOR {
                rep[i] = NO_NEIGHBOR;
            }
        }
        for i in 0..n {
            // A duplicate of a removed vertex is removed with it.
            if rep[i] != NO_NEIGHBOR && rep[rep[i] as usize] == NO_NEIGHBOR {
                rep[i] = NO_NEIGHBOR;
            }
        }
        for i in 0..n {
            let r = rep[i];
            if r == NO_NEIGHBOR {
                vertex_tetrahedron[i] = NO_NEIGHBOR;
            } else if r as usize != i {
                vertex_tetrahedron[i] = vertex_tetrahedron[r as usize];
            }
        }
        let hull: Vec<[u32; 3]> = per_chunk
            .par_iter()
            .flat_map_iter(|(_, ghosts)| ghosts.iter())
            .map(|&g| {
                let v = relabel(mesh.tets[g as usize].v());
                canonical_triangle([v[0], v[1], v[2]])
            })
            .collect();
        Triangulation3 {
            points,
            representative: rep,
            tetrahedra,
            neighbors,
            vertex_tetrahedron,
            hull,
        }
    }

    /// All points (the input, in input order, or for a [`crate::DelaunayMesh3`] every point
    /// inserted so far).
    pub fn points(&self) -> &[[f64; 3]] {
        &self.points
    }

    /// Positively oriented tetrahedra as indices into [`points`](Self::points).
    pub fn tetrahedra(&self) -> &[[u32; 4]] {
        &self.tetrahedra
    }

    /// Neighbour quadruples: `neighbors()[t][k]` is across facet `k` (opposite vertex `k`) of
    /// tetrahedron `t`, or [`NO_NEIGHBOR`] on the hull.
    pub fn neighbors(&self) -> &[[u32; 4]] {
        &self.neighbors
    }

    /// A tetrahedron incident to the vertex that stands for point `i` ([`NO_NEIGHBOR`] for a
    /// point removed from a [`crate::DelaunayMesh3`]).
    ///
    /// # Panics
    ///
    /// If `i` is not an index into [`points`](Self::points).
    pub fn vertex_tetrahedron(&self, i: u32) -> u32 {
        self.vertex_tetrahedron[i as usize]
    }

    /// Convex hull facets, each counter-clockwise seen from outside (so `orient3d(a, b, c, p) > 0`
    /// for a point `p` strictly outside) and rotated to start at its smallest index. Points lying
    /// on a hull facet or edge are hull vertices too, and coplanar hull facets are split
    /// (perturbed-)Delaunay.
    pub fn hull(&self) -> &[[u32; 3]] {
        &self.hull
    }

    /// The index of the point that stands for input point `i`: `i` itself, or for a duplicate the
    /// earlier-inserted point with the same coordinates; [`NO_NEIGHBOR`] for a point removed
    /// from a [`crate::DelaunayMesh3`] (and its duplicates), which is not in the triangulation.
    ///
    /// # Panics
    ///
    /// If `i` is not an index into [`points`](Self::points).
    pub fn representative(&self, i: u32) -> u32 {
        self.representative[i as usize]
    }

    /// Input indices that were merged into another point, with the point they were merged into.
    pub fn duplicates(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.representative
            .iter()
            .enumerate()
            .filter(|(i, r)| *i as u32 != **r && **r != NO_NEIGHBOR)
            .map(|(i, &r)| (i as u32, r))
    }

    /// The four corner points of tetrahedron `t`.
    ///
    /// # Panics
    ///
    /// If `t` is not a tetrahedron index.
    pub fn tetrahedron_points(&self, t: u32) -> [[f64; 3]; 4] {
        self.tetrahedra[t as usize].map(|v| self.points[v as usize])
    }

    /// Locates `p` by a remembering stochastic walk from tetrahedron `hint` (any value is
    /// accepted; an out-of-range hint starts from tetrahedron 0).
    ///
    /// The walk visits O(n^(1/3)) tetrahedra for a random hint and O(1) from a nearby one.
    pub fn locate(&self, p: [f64; 3], hint: u32) -> Location3 {
        let n = self.tetrahedra.len() as u32;
        let mut t = if hint < n { hint } else { 0 };
        let mut came_from = NO_NEIGHBOR;
        let mut rng = (p[0].to_bits()
            ^ p[1].to_bits().rotate_left(21)
            ^ p[2].to_bits().rotate_left(42)) as u32
            | 1;
        loop {
            let v = self.tetrahedra[t as usize];
            let q = v.map(|x| &self.points[x as usize]);
            let r = crate::mesh3::xorshift(&mut rng) as usize;
            let mut moved = false;
            for i in 0..4 {
                let k = (r + i) & 3;
                let nb = self.neighbors[t as usize][k];
                if nb == came_from && nb != NO_NEIGHBOR {
                    continue;
                }
                let mut s = q;
                s[k] = &p;
                if orient3d_sign(s[0], s[1], s[2], s[3]) < 0 {
                    if nb == NO_NEIGHBOR {
                        return Location3::Outside {
                            tetrahedron: t,
                            facet: k as u8,
                        };
                    }
                    came_from = t;
                    t = nb;
                    moved = true;
                    break;
                }
            }
            if !moved {
                return classify_inside(t, v, q, &p);
            }
        }
    }

    /// Checks every invariant with exact predicates: positive orientation, symmetric neighbours,
    /// the Delaunay property on every interior facet under the symbolic perturbation, a closed,
    /// convex, outward-oriented hull whose coplanar facets are perturbed-Delaunay too, exact
    /// tiling of the hull (volume, in big-integer arithmetic), the Euler characteristic
    /// `V − E + F − T = 1`, and that every input point is a vertex or a duplicate of one.
    ///
    /// # Errors
    ///
    /// The first violated invariant, described.
    pub fn validate(&self) -> Result<(), ValidationError> {
        validate(self)
    }
}

/// Classifies `p`, known to be in the closed tetrahedron `t`, by its zero orientations.
pub(crate) fn classify_inside(t: u32, v: [u32; 4], q: [&[f64; 3]; 4], p: &[f64; 3]) -> Location3 {
    let mut zero = [0usize; 4];
    let mut zeros = 0;
    for k in 0..4 {
        let mut s = q;
        s[k] = p;
        if orient3d_sign(s[0], s[1], s[2], s[3]) == 0 {
            zero[zeros] = k;
            zeros += 1;
        }
    }
    match zeros {
        0 => Location3::Tetrahedron(t),
        1 => Location3::Facet {
            tetrahedron: t,
            facet: zero[0] as u8,
        },
        2 => {
            let mut e = (0..4u8).filter(|&k| k as usize != zero[0] && k as usize != zero[1]);
            let a = e.next().unwrap_or(0);
            let b = e.next().unwrap_or(0);
            Location3::Edge {
                tetrahedron: t,
                edge: [a, b],
            }
        }
        _ => {
            let k = (0..4).find(|&k| !zero[..zeros].contains(&k)).unwrap_or(0);
            Location3::Vertex {
                vertex: v[k],
                tetrahedron: t,
            }
        }
    }
}

/// The triangle rotated so its smallest index comes first (orientation kept).
pub(crate) fn canonical_triangle(f: [u32; 3]) -> [u32; 3] {
    if f[0] <= f[1] && f[0] <= f[2] {
        f
    } else if f[1] <= f[2] {
        [f[1], f[2], f[0]]
    } else {
        [f[2], f[0], f[1]]
    }
}

fn validate(tri: &Triangulation3) -> Result<(), ValidationError> {
    let fail = |s: String| Err(ValidationError(s));
    let pts = &tri.points;
    let np = pts.len();
    let nt = tri.tetrahedra.len();
    if tri.neighbors.len() != nt {
        return fail("tetrahedra and neighbors have different lengths".into());
    }
    if tri.representative.len() != np || tri.vertex_tetrahedron.len() != np {
        return fail("per-point arrays have the wrong length".into());
    }
    if nt == 0 {
        return fail("no tetrahedra".into());
    }
    let mut used = vec![false; np];
    let mut boundary_facets: Vec<[u32; 3]> = Vec::new();
    for (t, tet) in tri.tetrahedra.iter().enumerate() {
        for &v in tet {
            if v as usize >= np {
                return fail(format!("tetrahedron {t} has vertex {v} out of range"));
            }
            used[v as usize] = true;
        }
        let q = tet.map(|v| &pts[v as usize]);
        if orient3d(q[0], q[1], q[2], q[3]) <= 0.0 {
            return fail(format!(
                "tetrahedron {t} {tet:?} is not positively oriented"
            ));
        }
        for (k, facet) in FACET_OUT.iter().enumerate() {
            let nb = tri.neighbors[t][k];
            let f = facet.map(|j| tet[j]);
            if nb == NO_NEIGHBOR {
                boundary_facets.push(canonical_triangle(f));
                continue;
            }
            let Some(ntet) = tri.tetrahedra.get(nb as usize) else {
                return fail(format!("tetrahedron {t} has neighbour {nb} out of range"));
            };
            let Some(kn) = (0..4).find(|&j| tri.neighbors[nb as usize][j] == t as u32) else {
                return fail(format!(
                    "neighbour {nb} of tetrahedron {t} does not point back"
                ));
            };
            // The neighbour's facet kn must be facet k reversed.
            let g = FACET_OUT[kn].map(|j| ntet[j]);
            let reversed = canonical_triangle([f[0], f[2], f[1]]);
            if canonical_triangle(g) != reversed {
                return fail(format!(
                    "tetrahedra {t} and {nb} do not share facet {k} with opposite orientations"
                ));
            }
            let d = &pts[ntet[kn] as usize];
            if insphere_sos(q[0], q[1], q[2], q[3], d) > 0 {
                return fail(format!(
                    "facet {k} of tetrahedron {t} is not (perturbed) Delaunay: vertex {} is \
                     inside the circumsphere",
                    ntet[kn]
                ));
            }
        }
    }
    for (i, &r) in tri.representative.iter().enumerate() {
        if r == NO_NEIGHBOR {
            if used[i] || tri.vertex_tetrahedron[i] != NO_NEIGHBOR {
                return fail(format!("point {i} is marked removed but is a vertex"));
            }
        } else if r as usize == i {
            if !used[i] {
                return fail(format!("point {i} is neither a vertex nor a duplicate"));
            }
        } else if r as usize >= np
            || tri.representative[r as usize] != r
            || pts[r as usize] != pts[i]
        {
            return fail(format!("point {i} is marked a duplicate of {r}, wrongly"));
        }
    }
    for (i, &t) in tri.vertex_tetrahedron.iter().enumerate() {
        let r = tri.representative[i];
        if r == NO_NEIGHBOR {
            continue;
        }
        if t as usize >= nt || !tri.tetrahedra[t as usize].contains(&r) {
            return fail(format!("vertex_tetrahedron of point {i} is wrong"));
        }
    }
    // The hull is exactly the set of boundary facets, each once.
    let mut hull_sorted = tri.hull.clone();
    hull_sorted.sort_unstable();
    boundary_facets.sort_unstable();
    if hull_sorted != boundary_facets {
        return fail(format!(
            "the {} hull facets are not the {} boundary facets of the tetrahedra",
            hull_sorted.len(),
            boundary_facets.len()
        ));
    }
    if hull_sorted.windows(2).any(|w| w[0] == w[1]) {
        return fail("a hull facet is listed twice".into());
    }
    // Closed, locally convex and perturbed-Delaunay hull: across each hull edge a → b of facet
    // (a, b, c) lies the facet with edge b → a; its third vertex x must not be in conflict with
    // the ghost on (a, b, c): not beyond, and if coplanar, outside the circumcircle.
    let mut directed: Vec<(u32, u32, u32, u32)> = Vec::with_capacity(3 * tri.hull.len());
    for (h, f) in tri.hull.iter().enumerate() {
        for e in 0..3 {
            directed.push((f[e], f[(e + 1) % 3], f[(e + 2) % 3], h as u32));
        }
    }
    directed.sort_unstable();
    if directed
        .windows(2)
        .any(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
    {
        return fail("a directed hull edge belongs to two hull facets".into());
    }
    let mut owner: Vec<u32> = vec![NO_NEIGHBOR; tri.hull.len()];
    {
        // Map hull facets to their tetrahedra in one pass.
        let mut index: Vec<([u32; 3], u32)> = tri
            .hull
            .iter()
            .enumerate()
            .map(|(h, f)| (*f, h as u32))
            .collect();
        index.sort_unstable();
        for (t, tet) in tri.tetrahedra.iter().enumerate() {
            for (k, facet) in FACET_OUT.iter().enumerate() {
                if tri.neighbors[t][k] == NO_NEIGHBOR {
                    let f = canonical_triangle(facet.map(|j| tet[j]));
                    if let Ok(pos) = index.binary_search_by(|probe| probe.0.cmp(&f)) {
                        owner[index[pos].1 as usize] = t as u32;
                    }
                }
            }
        }
    }
    for &(a, b, c, h) in &directed {
        let Ok(pos) = directed.binary_search_by(|probe| (probe.0, probe.1).cmp(&(b, a))) else {
            return fail(format!(
                "hull edge ({a}, {b}) has no facet on its other side"
            ));
        };
        let x = directed[pos].2;
        let (pa, pb, pc, px) = (
            &pts[a as usize],
            &pts[b as usize],
            &pts[c as usize],
            &pts[x as usize],
        );
        let o = orient3d(pa, pb, pc, px);
        if o > 0.0 {
            return fail(format!("hull is not convex at edge ({a}, {b})"));
        }
        if o == 0.0 {
            let t = owner[h as usize];
            if t == NO_NEIGHBOR {
                return fail(format!("hull facet {h} belongs to no tetrahedron"));
            }
            let q = tri.tetrahedra[t as usize].map(|v| &pts[v as usize]);
            if insphere_sos(q[0], q[1], q[2], q[3], px) > 0 {
                return fail(format!(
                    "coplanar hull facets at edge ({a}, {b}) are not (perturbed) Delaunay"
                ));
            }
        }
    }
    // Euler characteristic of a triangulated ball: V − E + F − T = 1.
    let mut edges: Vec<u64> = Vec::with_capacity(7 * nt);
    for tet in &tri.tetrahedra {
        for i in 0..4 {
            for j in i + 1..4 {
                let (lo, hi) = if tet[i] < tet[j] {
                    (tet[i], tet[j])
                } else {
                    (tet[j], tet[i])
                };
                edges.push((u64::from(lo) << 32) | u64::from(hi));
            }
        }
    }
    edges.sort_unstable();
    edges.dedup();
    let v = used.iter().filter(|&&u| u).count() as i64;
    let e = edges.len() as i64;
    let f = ((4 * nt + tri.hull.len()) / 2) as i64;
    let chi = v - e + f - nt as i64;
    if chi != 1 {
        return fail(format!("Euler characteristic V − E + F − T = {chi} ≠ 1"));
    }
    // Exact tiling: the tetrahedra's volumes sum to the volume enclosed by the hull.
    if !volumes_match(pts, &tri.tetrahedra, &tri.hull) {
        return fail("tetrahedron volumes do not sum to the hull's volume".into());
    }
    Ok(())
}

/// Whether the tetrahedra's signed volumes sum exactly to the volume enclosed by the hull
/// facets (coordinates scaled to integers by one power of two; `i128` when they are small,
/// big integers otherwise).
pub(crate) fn volumes_match(pts: &[[f64; 3]], tets: &[[u32; 4]], hull: &[[u32; 3]]) -> bool {
    let min_exp = pts
        .iter()
        .flatten()
        .filter(|x| **x != 0.0)
        .map(|&x| mantissa_exponent(x).1)
        .min()
        .unwrap_or(0);
    let origin = hull.first().map(|f| f[0]).unwrap_or(0);
    let small = pts.iter().flatten().all(|&x| {
        let (m, e) = mantissa_exponent(x);
        x == 0.0 || 64 - m.unsigned_abs().leading_zeros() as i32 + (e - min_exp) <= 30
    });
    if small {
        let s: Vec<[i128; 3]> = pts
            .iter()
            .map(|p| p.map(|x| to_scaled_i128(x, min_exp)))
            .collect();
        let vol = |a: u32, b: u32, c: u32, d: u32| -> i128 {
            let (a, b, c, d) = (s[a as usize], s[b as usize], s[c as usize], s[d as usize]);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let w = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
            u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
                + u[2] * (v[0] * w[1] - v[1] * w[0])
        };
        let total: i128 = tets.iter().map(|t| vol(t[0], t[1], t[2], t[3])).sum();
        let hull_total: i128 = hull.iter().map(|f| vol(origin, f[0], f[1], f[2])).sum();
        return total == hull_total;
    }
    let s: Vec<[BigInt; 3]> = pts
        .iter()
        .map(|p| p.map(|x| to_scaled_big(x, min_exp)))
        .collect();
    let vol = |a: u32, b: u32, c: u32, d: u32| -> BigInt {
        let (a, b, c, d) = (
            &s[a as usize],
            &s[b as usize],
            &s[c as usize],
            &s[d as usize],
        );
        let u: [BigInt; 3] = std::array::from_fn(|k| &b[k] - &a[k]);
        let v: [BigInt; 3] = std::array::from_fn(|k| &c[k] - &a[k]);
        let w: [BigInt; 3] = std::array::from_fn(|k| &d[k] - &a[k]);
        &u[0] * (&v[1] * &w[2] - &v[2] * &w[1]) - &u[1] * (&v[0] * &w[2] - &v[2] * &w[0])
            + &u[2] * (&v[0] * &w[1] - &v[1] * &w[0])
    };
    let mut total = BigInt::zero();
    for t in tets {
        total += vol(t[0], t[1], t[2], t[3]);
    }
    let mut hull_total = BigInt::zero();
    for f in hull {
        hull_total += vol(origin, f[0], f[1], f[2]);
    }
    total == hull_total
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

fn to_scaled_big(x: f64, min_exp: i32) -> BigInt {
    if x == 0.0 {
        return BigInt::zero();
    }
    let (m, e) = mantissa_exponent(x);
    BigInt::from(m) << ((e - min_exp) as usize)
}

fn to_scaled_i128(x: f64, min_exp: i32) -> i128 {
    if x == 0.0 {
        return 0;
    }
    let (m, e) = mantissa_exponent(x);
    i128::from(m) << ((e - min_exp) as u32)
}
