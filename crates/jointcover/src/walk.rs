//! Point location and segment tracing in the joint cover: the hot paths of path classification.
//!
//! Both walk the cell mesh from a hint cell. [`JointCover::locate`] is a remembering stochastic
//! walk (it terminates on any triangulation); [`JointCover::trace`] follows a segment from
//! cell to cell, leaving each cell through the face the segment crosses first among those with
//! the segment's end strictly beyond them (an exact orientation test), and reports the regions,
//! portals and obstacles it passes in order.

use finer_triangulate::predicates::{orient2d, orient3d};

use crate::cover::{JointCover, PortalId, RegionId};
use crate::graph::Crossing;
use crate::mesh::{CellKind, NONE};
use crate::scene::ObstacleId;

/// What lies at a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Location {
    /// The cell containing the point (on its boundary if the point is on a face).
    pub cell: u32,
    /// The region, if the cell is free.
    pub region: Option<RegionId>,
    /// The obstacle, if the cell is inside one.
    pub obstacle: Option<ObstacleId>,
}

/// One step of a traced walk.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WalkStep {
    /// Entered (or started in) a region.
    Region(RegionId),
    /// Crossed a portal.
    Portal(Crossing),
    /// Entered an obstacle's interior (the segment is not collision-free).
    Obstacle(ObstacleId),
}

/// Why a point could not be located or a segment traced.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum WalkError {
    /// The point is outside the workspace box (or not finite).
    #[error("point ({0}, {1}, {2}) is outside the workspace")]
    Outside(f64, f64, f64),
    /// The coordinate count does not match the scene's dimension.
    #[error("a {found}-coordinate point in a {dim}D scene")]
    Dimension {
        /// Coordinates given.
        found: usize,
        /// The scene's dimension.
        dim: usize,
    },
}

/// Where a trace ended, and how much work it did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TraceEnd {
    /// The cell containing the segment's end: a good hint for the next trace.
    pub cell: u32,
    /// Cells visited (the walk's steps).
    pub steps: usize,
}

impl JointCover {
    fn point3(&self, p: &[f64]) -> Result<[f64; 3], WalkError> {
        let dim = self.mesh.dim;
        if p.len() != dim {
            return Err(WalkError::Dimension {
                found: p.len(),
                dim,
            });
        }
        let q = [p[0], p[1], if dim == 3 { p[2] } else { 0.0 }];
        let inside = (0..dim)
            .all(|k| q[k].is_finite() && self.bounds.0[k] <= q[k] && q[k] <= self.bounds.1[k]);
        if inside {
            Ok(q)
        } else {
            Err(WalkError::Outside(q[0], q[1], q[2]))
        }
    }

    /// Signed orientation of point `p` relative to face `k` of cell `c`: positive on the cell's
    /// side, negative beyond the face, zero on its plane. Exact.
    #[inline]
    fn side_of_face(&self, c: u32, k: usize, p: &[f64; 3]) -> f64 {
        let v = &self.mesh.cells[c as usize];
        let pt = |i: usize| &self.mesh.points[v[i] as usize];
        if self.mesh.dim == 2 {
            // Edge k of a counter-clockwise triangle runs from vertex k+1 to k+2.
            let a = pt((k + 1) % 3);
            let b = pt((k + 2) % 3);
            orient2d(&[a[0], a[1]], &[b[0], b[1]], &[p[0], p[1]])
        } else {
            // Replacing vertex k by p keeps the orientation positive on the cell's side.
            let mut q = [pt(0), pt(1), pt(2), pt(3)];
            q[k] = p;
            orient3d(q[0], q[1], q[2], q[3])
        }
    }

    /// The cell containing point `p` (given in the scene's dimension), walking from cell `hint`
    /// (any value; an out-of-range hint starts from cell 0).
    ///
    /// # Errors
    /// The point is outside the workspace box or has the wrong number of coordinates.
    pub fn locate(&self, p: &[f64], hint: u32) -> Result<Location, WalkError> {
        let q = self.point3(p)?;
        let cell = self.locate_cell(&q, hint);
        Ok(self.location_of(cell))
    }

    fn location_of(&self, cell: u32) -> Location {
        let (region, obstacle) = match self.mesh.kind[cell as usize] {
            CellKind::Free => (self.cell_region(cell), None),
            CellKind::Obstacle(o) => (None, Some(o)),
        };
        Location {
            cell,
            region,
            obstacle,
        }
    }

    /// Remembering stochastic walk to the cell containing `q` (inside the box).
    fn locate_cell(&self, q: &[f64; 3], hint: u32) -> u32 {
        let n = self.mesh.cells.len() as u32;
        let arity = self.mesh.arity();
        let mut c = if hint < n { hint } else { 0 };
        let mut came_from = NONE;
        let mut rng = (q[0].to_bits() ^ q[1].to_bits().rotate_left(21) ^ q[2].to_bits()) as u32 | 1;
        // The walk terminates with probability one; the bound only guards a broken mesh.
        for _ in 0..4 * n as usize + 16 {
            rng ^= rng << 13;
            rng ^= rng >> 17;
            rng ^= rng << 5;
            let start = rng as usize % arity;
            let mut moved = false;
            for i in 0..arity {
                let k = (start + i) % arity;
                let nb = self.mesh.neighbors[c as usize][k];
                if nb == NONE || nb == came_from {
                    continue;
                }
                if self.side_of_face(c, k, q) < 0.0 {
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

    /// Traces the segment from `p` to `q` (in the scene's dimension) through the cells,
    /// appending to `out` the region it starts in (unless `out` already ends there, as when
    /// tracing a polyline segment by segment), then every portal and region it passes, and every
    /// obstacle interior it enters. Returns the cell holding `q` (a hint for the next call) and
    /// the number of cells visited. `out` is appended to, not cleared.
    ///
    /// # Errors
    /// An end point is outside the workspace box or has the wrong number of coordinates.
    pub fn trace_into(
        &self,
        p: &[f64],
        q: &[f64],
        hint: u32,
        out: &mut Vec<WalkStep>,
    ) -> Result<TraceEnd, WalkError> {
        let p = self.point3(p)?;
        let q = self.point3(q)?;
        let mut c = self.locate_cell(&p, hint);
        self.push_cell(c, out);
        let arity = self.mesh.arity();
        let dir = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
        let mut steps = 1usize;
        let limit = 4 * self.mesh.cells.len() + 16;
        let mut t_here = 0.0f64;
        let mut previous = NONE;
        loop {
            // Faces with q strictly beyond them; leave through the one the segment meets first.
            // The face just entered by is tried only if no other face qualifies (a degenerate
            // walk along a face plane), which saves a quarter of the orientation tests.
            let mut best: Option<(f64, usize)> = None;
            for pass in 0..2 {
                for k in 0..arity {
                    let nb = self.mesh.neighbors[c as usize][k];
                    if nb == NONE || (nb == previous) != (pass == 1) {
                        continue;
                    }
                    if self.side_of_face(c, k, &q) >= 0.0 {
                        continue;
                    }
                    let t = self.crossing_parameter(c, k, &p, &dir).max(t_here);
                    if best.is_none_or(|(bt, _)| t < bt) {
                        best = Some((t, k));
                    }
                }
                if best.is_some() || previous == NONE {
                    break;
                }
            }
            let Some((t, k)) = best else {
                break;
            };
            t_here = t;
            let nb = self.mesh.neighbors[c as usize][k];
            let (rc, rn) = (self.region_of[c as usize], self.region_of[nb as usize]);
            if rc != NONE && rn != NONE && rc != rn {
                let portal = self.face_portal[c as usize][k];
                if portal != NONE {
                    out.push(WalkStep::Portal(Crossing {
                        portal: PortalId(portal),
                        forward: self.portals[portal as usize].regions[0] == RegionId(rc),
                    }));
                }
                out.push(WalkStep::Region(RegionId(rn)));
            } else if rn != NONE && rc != rn {
                out.push(WalkStep::Region(RegionId(rn)));
            } else if let CellKind::Obstacle(o) = self.mesh.kind[nb as usize]
                && self.mesh.kind[c as usize] != CellKind::Obstacle(o)
            {
                out.push(WalkStep::Obstacle(o));
            }
            previous = c;
            c = nb;
            steps += 1;
            if steps > limit {
                break;
            }
        }
        Ok(TraceEnd { cell: c, steps })
    }

    /// [`Self::trace_into`] into a new vector.
    ///
    /// # Errors
    /// As [`Self::trace_into`].
    pub fn trace(&self, p: &[f64], q: &[f64], hint: u32) -> Result<Vec<WalkStep>, WalkError> {
        let mut out = Vec::new();
        self.trace_into(p, q, hint, &mut out)?;
        Ok(out)
    }

    /// Records the cell a segment starts in, unless the walk already stands there (the end of
    /// the previous segment of a polyline).
    fn push_cell(&self, c: u32, out: &mut Vec<WalkStep>) {
        let step = match self.mesh.kind[c as usize] {
            CellKind::Free => WalkStep::Region(RegionId(self.region_of[c as usize])),
            CellKind::Obstacle(o) => WalkStep::Obstacle(o),
        };
        if out.last() != Some(&step) {
            out.push(step);
        }
    }

    /// Where along `p + t * dir` the line meets the plane (line in 2D) of face `k` of cell `c`;
    /// floating point, only used to order the faces a walk may leave by.
    fn crossing_parameter(&self, c: u32, k: usize, p: &[f64; 3], dir: &[f64; 3]) -> f64 {
        let (f, n) = self.mesh.face_array(c, k);
        let a = self.mesh.points[f[0] as usize];
        let b = self.mesh.points[f[1] as usize];
        let normal = if n == 2 {
            [-(b[1] - a[1]), b[0] - a[0], 0.0]
        } else {
            let cpt = self.mesh.points[f[2] as usize];
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let w = [cpt[0] - a[0], cpt[1] - a[1], cpt[2] - a[2]];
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
}
