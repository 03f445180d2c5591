//! A walk-only copy of the cell mesh, laid out for [`JointCover::locate`] and
//! [`JointCover::trace`].
//!
//! A walk step reads one cell: its corners' coordinates, its neighbours, its region or obstacle.
//! In [`CellMesh`] those live in five arrays indexed by cell number, and cell numbers follow
//! the triangulation's construction (insertion, refinement), so neighbouring cells are far
//! apart in memory: on the 1,000-box benchmark a third of all neighbour links jump more than a
//! million cells, and a step costs several cache misses. Here each cell is one 128-byte record
//! (a pair of cache lines: corner coordinates, neighbours, region, obstacle, portal
//! directions; face portals, read only where a walk changes region, lie beside), and the
//! records are sorted along a Hilbert curve through the cells' centroids, so the cells of a
//! walk are mostly close in memory. A walk asks for the records of the cells it may enter
//! next before deciding where to go ([`prefetch`]), so the unavoidable miss of entering a
//! cell never seen before overlaps the orientation tests.
//!
//! The records keep each cell's vertex order, and walks over them make exactly the decisions
//! the walks over [`CellMesh`] made: the same exact orientation signs (computed four at a time
//! by [`face_signs_3d`], with the exact predicate deciding whatever its filter cannot), the same
//! floating-point crossing parameters in the same face order. Cell numbers are translated back
//! at the end. The index also holds a coarse *jump grid*: one cell near the centre of each grid
//! box, so a point located from a far hint can be walked to from nearby (see
//! [`WalkIndex::grid_start`] and `JointCover::locate_record`).
//!
//! The index is built once a cover's walks have earned it (`crate::walk`): about 1.1 s for the
//! 5.5M tetrahedra of the 1,000-box benchmark on the 2-core sandbox, against 7–8 s for the
//! decomposition (2.5 s before the cells were sorted by the table-driven
//! `finer_triangulate::order::hilbert_3d`). It takes 128 bytes per cell, 16 more for the face portals and 8 for translation tables (about
//! 840 MB there). Records of 64 bytes with corners as indices into a copy of the points (half
//! the memory) measured about 8 % slower on that benchmark.
//!
//! [`JointCover::locate`]: crate::JointCover::locate
//! [`JointCover::trace`]: crate::JointCover::trace

use rayon::iter::{IntoParallelIterator, IntoParallelRefIterator, ParallelIterator};
use rayon::slice::ParallelSliceMut;

use finer_triangulate::order::{BITS_3D, hilbert_3d};
use finer_triangulate::predicates::{orient2d, orient3d, sign};

use crate::cover::{Portal, RegionId};
use crate::mesh::{CellKind, CellMesh, NONE};

/// One cell as a walk reads it: 128 bytes, a pair of cache lines.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(128))]
pub(crate) struct WalkCell {
    /// Corner coordinates in the cell's vertex order (2D: the fourth is zero).
    pub(crate) p: [[f64; 3]; 4],
    /// Neighbour across the face opposite corner `k`, as a record index, or [`NONE`].
    pub(crate) nb: [u32; 4],
    /// The cell's region, or [`NONE`] for an obstacle cell.
    pub(crate) region: u32,
    /// The obstacle the cell is inside, or [`NONE`] for a free cell.
    pub(crate) obstacle: u32,
    /// Bit `k` is set when the face opposite corner `k` is on a portal that a walk leaving
    /// the cell through it crosses forward (from the portal's first region).
    pub(crate) forward: u8,
}

/// Rounding-error bound factor of the orientation determinants below, `64 u` with
/// `u = 2^-53` (the bound of `finer_triangulate`'s semi-static orient3d filter, derived there:
/// a degree-3 expression of coordinate differences with at most 5 roundings after them).
const ORIENT_BOUND: f64 = 64.0 / 9_007_199_254_740_992.0;
/// Below this the error bound might have underflowed: decide exactly.
const ORIENT_TINY: f64 = 1e-250;

/// Signs of `orient3d` of the tetrahedron `p` with `q` in place of each corner in turn.
///
/// With `u_i = p_i - q`, replacing corner `k` by `q` and moving `q` to the front gives
/// `orient3d = ± det[u_a, u_b, u_c]` over the other three corners, and the four determinants
/// share two cross products: `u_1·(u_2×u_3)`, `-u_0·(u_2×u_3)`, `u_3·(u_0×u_1)`,
/// `-u_2·(u_0×u_1)`. Each has the form the semi-static filter bounds (Meyer and Pion's FPG,
/// as in `finer_triangulate`'s `filter3`): its rounding error is below
/// `64 u · Mx · My · Mz` with `M` the largest absolute difference per axis (taken here over
/// all four `u_i`, which only widens the bound). A determinant within the bound is decided by
/// the exact predicate on the original points.
#[inline(always)]
fn face_signs_3d(p: &[[f64; 3]; 4], q: &[f64; 3]) -> [i8; 4] {
    let u = p.map(|x| [x[0] - q[0], x[1] - q[1], x[2] - q[2]]);
    let cross = |a: &[f64; 3], b: &[f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let c23 = cross(&u[2], &u[3]);
    let c01 = cross(&u[0], &u[1]);
    let det = [
        dot(&u[1], &c23),
        -dot(&u[0], &c23),
        dot(&u[3], &c01),
        -dot(&u[2], &c01),
    ];
    let m = |k: usize| {
        let a = u[0][k].abs().max(u[1][k].abs());
        let b = u[2][k].abs().max(u[3][k].abs());
        a.max(b)
    };
    let eps = ORIENT_BOUND * m(0) * m(1) * m(2);
    let mut s = [0i8; 4];
    for k in 0..4 {
        s[k] = if eps > ORIENT_TINY && det[k] > eps {
            1
        } else if eps > ORIENT_TINY && det[k] < -eps {
            -1
        } else {
            let mut v = [&p[0], &p[1], &p[2], &p[3]];
            v[k] = q;
            sign(orient3d(v[0], v[1], v[2], v[3]))
        };
    }
    s
}

/// Boxes per axis and the cell started from in each (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct JumpGrid {
    lo: [f64; 3],
    /// Boxes per unit length, per axis.
    scale: [f64; 3],
    dims: [usize; 3],
    /// Record index of a cell near each box's centre, x fastest.
    start: Vec<u32>,
}

/// The walk-only mesh (see the module documentation).
#[derive(Debug, Clone)]
pub(crate) struct WalkIndex {
    /// 2 or 3.
    pub(crate) dim: usize,
    /// Cells in Hilbert order of their centroids.
    pub(crate) cells: Vec<WalkCell>,
    /// Cell number in [`CellMesh`] of each record.
    pub(crate) mesh_cell: Vec<u32>,
    /// Record index of each [`CellMesh`] cell.
    pub(crate) record: Vec<u32>,
    /// Portal of each face of each record (as [`crate::JointCover::face_portal`]).
    pub(crate) face_portal: Vec<[u32; 4]>,
    grid: JumpGrid,
}

/// Asks the memory system for record `r` without waiting for it (a no-op off x86-64).
#[inline(always)]
pub(crate) fn prefetch(cells: &[WalkCell], r: u32) {
    #[cfg(target_arch = "x86_64")]
    if let Some(cell) = cells.get(r as usize) {
        safe_arch::prefetch_t0(cell);
        safe_arch::prefetch_t0(&cell.nb);
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (cells, r);
}

impl WalkIndex {
    /// Builds the index of `mesh` with its cells' regions and face portals, inside `bounds`.
    pub(crate) fn build(
        mesh: &CellMesh,
        region_of: &[u32],
        face_portal: &[[u32; 4]],
        portals: &[Portal],
        bounds: &([f64; 3], [f64; 3]),
    ) -> WalkIndex {
        let n = mesh.cells.len();
        let (lo, hi) = *bounds;
        let cells_per_unit = ((1u64 << BITS_3D) - 1) as f64;
        let quantize = |x: f64, k: usize| -> u32 {
            let extent = hi[k] - lo[k];
            if extent > 0.0 {
                (((x - lo[k]) / extent).clamp(0.0, 1.0) * cells_per_unit) as u32
            } else {
                0
            }
        };
        let mut keyed: Vec<(u64, u32)> = (0..n as u32)
            .into_par_iter()
            .map(|c| {
                let g = mesh.centroid(c);
                let key = hilbert_3d([quantize(g[0], 0), quantize(g[1], 1), quantize(g[2], 2)]);
                (key, c)
            })
            .collect();
        keyed.par_sort_unstable();
        let mesh_cell: Vec<u32> = keyed.into_iter().map(|(_, c)| c).collect();
        let mut record = vec![NONE; n];
        for (r, &c) in mesh_cell.iter().enumerate() {
            record[c as usize] = r as u32;
        }
        let arity = mesh.arity();
        let cells = mesh_cell
            .par_iter()
            .map(|&c| {
                let mut p = [[0.0; 3]; 4];
                let mut nb = [NONE; 4];
                for k in 0..arity {
                    p[k] = mesh.points[mesh.cells[c as usize][k] as usize];
                    let m = mesh.neighbors[c as usize][k];
                    nb[k] = if m == NONE { NONE } else { record[m as usize] };
                }
                let region = region_of[c as usize];
                let mut forward = 0u8;
                for (k, &portal) in face_portal[c as usize].iter().enumerate() {
                    if portals
                        .get(portal as usize)
                        .is_some_and(|x| x.regions[0] == RegionId(region))
                    {
                        forward |= 1 << k;
                    }
                }
                WalkCell {
                    p,
                    nb,
                    forward,
                    region,
                    obstacle: match mesh.kind[c as usize] {
                        CellKind::Free => NONE,
                        CellKind::Obstacle(o) => o.0,
                    },
                }
            })
            .collect();
        let face_portal = mesh_cell
            .par_iter()
            .map(|&c| face_portal[c as usize])
            .collect();
        let mut index = WalkIndex {
            dim: mesh.dim,
            cells,
            mesh_cell,
            record,
            face_portal,
            grid: JumpGrid {
                lo,
                scale: [0.0; 3],
                dims: [1; 3],
                start: Vec::new(),
            },
        };
        index.grid = index.jump_grid(bounds);
        index
    }

    /// About one grid box per 128 cells, boxes as close to cubes as the workspace allows, each
    /// started from the cell a walk from the previous box's cell finds at its centre (boxes
    /// visited back and forth, so each walk is one box long).
    fn jump_grid(&self, bounds: &([f64; 3], [f64; 3])) -> JumpGrid {
        let (lo, hi) = *bounds;
        let extent: Vec<f64> = (0..self.dim).map(|k| (hi[k] - lo[k]).max(0.0)).collect();
        let volume: f64 = extent.iter().product();
        let boxes = (self.cells.len() / 128).max(1) as f64;
        let side = if volume > 0.0 {
            (volume / boxes).powf(1.0 / self.dim as f64)
        } else {
            0.0
        };
        let mut dims = [1usize; 3];
        let mut scale = [0.0; 3];
        for k in 0..self.dim {
            if side > 0.0 && extent[k] > 0.0 {
                dims[k] = ((extent[k] / side).round() as usize).clamp(1, 1024);
                scale[k] = dims[k] as f64 / extent[k];
            }
        }
        let centre = |k: usize, i: usize| {
            if scale[k] > 0.0 {
                lo[k] + (i as f64 + 0.5) / scale[k]
            } else {
                lo[k]
            }
        };
        let mut start = vec![0u32; dims[0] * dims[1] * dims[2]];
        let mut at = 0u32;
        for iz in 0..dims[2] {
            for j in 0..dims[1] {
                let iy = if iz % 2 == 0 { j } else { dims[1] - 1 - j };
                for i in 0..dims[0] {
                    let ix = if (iz * dims[1] + j) % 2 == 0 {
                        i
                    } else {
                        dims[0] - 1 - i
                    };
                    let q = [centre(0, ix), centre(1, iy), centre(2, iz)];
                    if !self.cells.is_empty() {
                        at = self.walk_to(&q, at);
                    }
                    start[ix + dims[0] * (iy + dims[1] * iz)] = at;
                }
            }
        }
        JumpGrid {
            lo,
            scale,
            dims,
            start,
        }
    }

    /// The record of the grid box holding `q` (clamped into the grid).
    #[inline]
    pub(crate) fn grid_start(&self, q: &[f64; 3]) -> u32 {
        let g = &self.grid;
        let mut i = [0usize; 3];
        for k in 0..3 {
            let x = ((q[k] - g.lo[k]) * g.scale[k]).max(0.0) as usize;
            i[k] = x.min(g.dims[k] - 1);
        }
        g.start
            .get(i[0] + g.dims[0] * (i[1] + g.dims[1] * i[2]))
            .copied()
            .unwrap_or(0)
    }

    /// Signs of the orientation of point `q` relative to each face of `cell`: positive on the
    /// cell's side, negative beyond the face, zero on its plane (2D: the fourth is 1). Exact:
    /// the signs of [`orient2d`] and [`orient3d`] with `q` in place of the face's opposite
    /// corner, as the walks over [`CellMesh`] computed them one face at a time.
    #[inline(always)]
    pub(crate) fn face_signs(&self, cell: &WalkCell, q: &[f64; 3]) -> [i8; 4] {
        let p = &cell.p;
        if self.dim == 2 {
            // Edge k of a counter-clockwise triangle runs from vertex k+1 to k+2.
            let side = |k: usize| {
                let a = &p[(k + 1) % 3];
                let b = &p[(k + 2) % 3];
                sign(orient2d(&[a[0], a[1]], &[b[0], b[1]], &[q[0], q[1]]))
            };
            [side(0), side(1), side(2), 1]
        } else {
            face_signs_3d(p, q)
        }
    }

    /// Whether `q` is strictly inside record `c` (on no face's plane).
    pub(crate) fn strictly_inside(&self, c: u32, q: &[f64; 3]) -> bool {
        let s = self.face_signs(&self.cells[c as usize], q);
        s[..=self.dim].iter().all(|&x| x > 0)
    }

    /// Remembering stochastic walk from record `from` to the record containing `q`.
    pub(crate) fn walk_to(&self, q: &[f64; 3], from: u32) -> u32 {
        let n = self.cells.len() as u32;
        let arity = self.dim + 1;
        let mut c = if from < n { from } else { 0 };
        let mut came_from = NONE;
        let mut rng = (q[0].to_bits() ^ q[1].to_bits().rotate_left(21) ^ q[2].to_bits()) as u32 | 1;
        // The walk terminates with probability one; the bound only guards a broken mesh.
        for _ in 0..4 * n as usize + 16 {
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            let start = rng as usize % arity;
            let cell = &self.cells[c as usize];
            let signs = self.face_signs(cell, q);
            let mut moved = false;
            for i in 0..arity {
                let k = (start + i) % arity;
                let nb = cell.nb[k];
                if nb == NONE || nb == came_from {
                    continue;
                }
                if signs[k] < 0 {
                    came_from = c;
                    c = nb;
                    moved = true;
                    break;
                }
            }
            if !moved {
                return c;
            }
        }
        c
    }

    /// Where along `p + t * dir` the line meets the plane (line in 2D) of face `k` of `cell`;
    /// floating point, only used to order the faces a walk may leave by.
    #[inline(always)]
    pub(crate) fn crossing_parameter(
        &self,
        cell: &WalkCell,
        k: usize,
        p: &[f64; 3],
        dir: &[f64; 3],
    ) -> f64 {
        let mut f = [&cell.p[0]; 3];
        let mut m = 0;
        for j in 0..=self.dim {
            if j != k {
                f[m] = &cell.p[j];
                m += 1;
            }
        }
        face_crossing(self.dim, f, p, dir)
    }
}

/// Where the segment `p + t dir` meets the line (2D: through `face[0]`, `face[1]`) or plane (3D)
/// of a face, as `t`; infinite when it runs parallel. The one formula both kinds of walk use
/// (`crate::walk_direct` too), so that they order crossings alike.
pub(crate) fn face_crossing(dim: usize, face: [&[f64; 3]; 3], p: &[f64; 3], dir: &[f64; 3]) -> f64 {
    let [a, b, c] = face;
    let normal = if dim == 2 {
        [-(b[1] - a[1]), b[0] - a[0], 0.0]
    } else {
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ]
    };
    let denom = normal[0] * dir[0] + normal[1] * dir[1] + normal[2] * dir[2];
    let num = normal[0] * (a[0] - p[0]) + normal[1] * (a[1] - p[1]) + normal[2] * (a[2] - p[2]);
    if denom == 0.0 {
        f64::INFINITY
    } else {
        let t = num / denom;
        if t.is_finite() { t } else { f64::INFINITY }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn expected(p: &[[f64; 3]; 4], q: &[f64; 3]) -> [i8; 4] {
        std::array::from_fn(|k| {
            let mut v = [&p[0], &p[1], &p[2], &p[3]];
            v[k] = q;
            sign(orient3d(v[0], v[1], v[2], v[3]))
        })
    }

    /// The shared-cross-product signs equal the exact predicate's, on random tetrahedra and
    /// on degenerate ones: integer grids (many exact zeros), `q` at a corner, on an edge's
    /// line or in a face's plane, and nearly flat tetrahedra.
    #[test]
    fn face_signs_3d_are_the_exact_orientations() {
        let mut rng = Lcg(3);
        for i in 0..20_000 {
            let mut r = |scale: f64| {
                let x = rng.next();
                if i % 3 == 0 {
                    (x * 4.0).floor()
                } else {
                    x * scale
                }
            };
            let mut p: [[f64; 3]; 4] = std::array::from_fn(|_| [r(1.0), r(1.0), r(1.0)]);
            if i % 7 == 0 {
                // Nearly flat: the fourth corner just off the plane of the others.
                let t = [r(1.0), r(1.0)];
                for k in 0..3 {
                    p[3][k] = p[0][k] + t[0] * (p[1][k] - p[0][k]) + t[1] * (p[2][k] - p[0][k]);
                }
                p[3][2] += 1e-17;
            }
            let mut q = [r(1.0), r(1.0), r(1.0)];
            match i % 5 {
                1 => q = p[i % 4],
                2 => {
                    for k in 0..3 {
                        q[k] = p[0][k] + 0.5 * (p[1][k] - p[0][k]);
                    }
                }
                3 => {
                    for k in 0..3 {
                        q[k] = p[1][k] + (p[2][k] - p[1][k]) + (p[3][k] - p[1][k]);
                    }
                }
                _ => {}
            }
            assert_eq!(face_signs_3d(&p, &q), expected(&p, &q), "{p:?} {q:?}");
        }
    }
}
