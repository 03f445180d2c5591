//! Point location and segment tracing in the joint cover: the hot paths of path classification.
//!
//! Both walk the cell mesh from a hint cell. [`JointCover::locate`] is a remembering stochastic
//! walk (it terminates on any triangulation); [`JointCover::trace`] follows a segment from
//! cell to cell, leaving each cell through the face the segment crosses first among those with
//! the segment's end strictly beyond them (an exact orientation test), and reports the regions,
//! portals and obstacles it passes in order.
//!
//! The walks run over a walk-only copy of the mesh laid out for them (`crate::walk_index`)
//! once it is worth building: a new or just edited cover walks the cell arrays directly
//! (`crate::walk_direct`) until its walks have visited as many cells as the mesh has, about
//! when the index's build cost has been lost to the slower steps (the rent-or-buy rule, at most
//! twice the better of the two choices). So a few walks after an incremental update cost a few
//! walks, not an index build. Both kinds of walk make the same decisions, which the
//! differential tests check (`tests/walk_differential.rs`). [`JointCover::prepare_walks`]
//! builds the index at once.

use crate::cover::{JointCover, PortalId, RegionId};
use crate::graph::Crossing;
use crate::mesh::{CellKind, NONE};
use crate::scene::ObstacleId;
use crate::walk_direct;
use crate::walk_index::{WalkIndex, prefetch};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A cover's walk index and what decides when to build it.
#[derive(Debug, Default)]
pub(crate) struct Walks {
    index: OnceLock<WalkIndex>,
    /// Cells visited by direct walks (without the index) since the cover was built or edited.
    direct_steps: AtomicUsize,
}

impl Clone for Walks {
    fn clone(&self) -> Self {
        Walks {
            index: self.index.clone(),
            direct_steps: AtomicUsize::new(self.direct_steps.load(Ordering::Relaxed)),
        }
    }
}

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

    /// The walk-only copy of the mesh, built now if it is not yet.
    fn walk_index(&self) -> &WalkIndex {
        self.walks.index.get_or_init(|| {
            WalkIndex::build(
                &self.mesh,
                &self.region_of,
                &self.face_portal,
                &self.portals,
                &self.bounds,
            )
        })
    }

    /// The walk index if it is built or now worth building (direct walks have visited as many
    /// cells as the mesh has), else `None`: walk the cell arrays.
    fn walk_index_if_worth_it(&self) -> Option<&WalkIndex> {
        if let Some(w) = self.walks.index.get() {
            return Some(w);
        }
        (self.walks.direct_steps.load(Ordering::Relaxed) >= self.mesh.cells.len())
            .then(|| self.walk_index())
    }

    fn count_direct_steps(&self, steps: usize) {
        self.walks.direct_steps.fetch_add(steps, Ordering::Relaxed);
    }

    /// Builds the walk index now (the first walks would otherwise run without it until it pays
    /// for itself): for a cover about to be walked a lot, or to time walks without the build.
    pub fn prepare_walks(&self) {
        self.walk_index();
    }

    /// Drops the walk index and the walk count: for code that edits the cells in place.
    pub(crate) fn forget_walks(&mut self) {
        self.walks = Walks::default();
    }

    /// The cell containing point `p` (given in the scene's dimension), walking from cell `hint`
    /// (any value; an out-of-range hint starts from cell 0).
    ///
    /// # Errors
    /// The point is outside the workspace box or has the wrong number of coordinates.
    pub fn locate(&self, p: &[f64], hint: u32) -> Result<Location, WalkError> {
        let q = self.point3(p)?;
        let cell = match self.walk_index_if_worth_it() {
            Some(w) => w.mesh_cell[self.locate_record(w, &q, hint) as usize],
            None => {
                let (cell, steps) = walk_direct::locate_cell(self, &q, hint);
                self.count_direct_steps(steps);
                cell
            }
        };
        Ok(self.location_of(cell))
    }

    /// The cell [`Self::locate`] finds, by the walk over the cell arrays whatever the walk
    /// index's state: the reference the differential tests compare the indexed walk against.
    ///
    /// # Errors
    /// As [`Self::locate`].
    #[doc(hidden)]
    pub fn locate_direct(&self, p: &[f64], hint: u32) -> Result<u32, WalkError> {
        let q = self.point3(p)?;
        Ok(walk_direct::locate_cell(self, &q, hint).0)
    }

    /// [`Self::trace_into`] by the walk over the cell arrays whatever the walk index's state:
    /// the reference the differential tests compare the indexed walk against.
    ///
    /// # Errors
    /// As [`Self::trace_into`].
    #[doc(hidden)]
    pub fn trace_direct_into(
        &self,
        p: &[f64],
        q: &[f64],
        hint: u32,
        out: &mut Vec<WalkStep>,
    ) -> Result<TraceEnd, WalkError> {
        let p = self.point3(p)?;
        let q = self.point3(q)?;
        let (cell, steps) = walk_direct::trace_into(self, &p, &q, hint, out);
        Ok(TraceEnd { cell, steps })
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

    /// The record (in `w`) of the cell containing `q` (inside the box): the cell a remembering
    /// stochastic walk from cell `hint` (cell 0 if out of range) ends in.
    ///
    /// When the jump grid offers a start closer to `q` than the hint, the walk starts there
    /// instead; if it ends in a cell with `q` strictly inside, that is the one cell any walk
    /// ends in. Otherwise (`q` on a face, edge or vertex, where the answer depends on the walk's
    /// path) the walk from the hint decides, as it always did.
    fn locate_record(&self, w: &WalkIndex, q: &[f64; 3], hint: u32) -> u32 {
        let from = w.record[if (hint as usize) < w.record.len() {
            hint as usize
        } else {
            0
        }];
        let jump = w.grid_start(q);
        if jump != from {
            let d2 = |r: u32| {
                let v = &w.cells[r as usize].p[0];
                (v[0] - q[0]).powi(2) + (v[1] - q[1]).powi(2) + (v[2] - q[2]).powi(2)
            };
            if d2(jump) < d2(from) {
                let c = w.walk_to(q, jump);
                if w.strictly_inside(c, q) {
                    return c;
                }
            }
        }
        w.walk_to(q, from)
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
        let Some(w) = self.walk_index_if_worth_it() else {
            let (cell, steps) = walk_direct::trace_into(self, &p, &q, hint, out);
            self.count_direct_steps(steps);
            return Ok(TraceEnd { cell, steps });
        };
        let mut c = self.locate_record(w, &p, hint);
        self.push_cell(w.mesh_cell[c as usize], out);
        let arity = w.dim + 1;
        let dir = [q[0] - p[0], q[1] - p[1], q[2] - p[2]];
        let mut steps = 1usize;
        let limit = 4 * w.cells.len() + 16;
        let mut t_here = 0.0f64;
        let mut previous = NONE;
        loop {
            let cell = &w.cells[c as usize];
            // Every step enters a cell never read before: ask for the records of the cells
            // it may enter next now, so that their loads overlap the orientation tests.
            for &nb in &cell.nb {
                if nb != previous {
                    prefetch(&w.cells, nb);
                }
            }
            // Faces with q strictly beyond them; leave through the one the segment meets first.
            // The face just entered by is tried only if no other face qualifies (a degenerate
            // walk along a face plane), which saves a quarter of the orientation tests.
            let signs = w.face_signs(cell, &q);
            let mut best: Option<(f64, usize)> = None;
            for k in 0..arity {
                let nb = cell.nb[k];
                if nb == NONE || nb == previous || signs[k] >= 0 {
                    continue;
                }
                let t = w.crossing_parameter(cell, k, &p, &dir).max(t_here);
                if best.is_none_or(|(bt, _)| t < bt) {
                    best = Some((t, k));
                }
            }
            if best.is_none() && previous != NONE {
                // The face just entered by, tried only if no other face qualifies (a
                // degenerate walk along a face plane).
                for k in 0..arity {
                    let nb = cell.nb[k];
                    if nb == NONE || nb != previous || signs[k] >= 0 {
                        continue;
                    }
                    let t = w.crossing_parameter(cell, k, &p, &dir).max(t_here);
                    if best.is_none_or(|(bt, _)| t < bt) {
                        best = Some((t, k));
                    }
                }
            }
            let Some((t, k)) = best else {
                break;
            };
            t_here = t;
            let nb = cell.nb[k];
            let next = &w.cells[nb as usize];
            let (rc, rn) = (cell.region, next.region);
            if rc != NONE && rn != NONE && rc != rn {
                let portal = w.face_portal[c as usize][k];
                if portal != NONE {
                    out.push(WalkStep::Portal(Crossing {
                        portal: PortalId(portal),
                        forward: cell.forward & (1 << k) != 0,
                    }));
                }
                out.push(WalkStep::Region(RegionId(rn)));
            } else if rn != NONE && rc != rn {
                out.push(WalkStep::Region(RegionId(rn)));
            } else if rn == NONE {
                // Only obstacle cells have no region.
                let o = next.obstacle;
                if o != NONE && cell.obstacle != o {
                    out.push(WalkStep::Obstacle(ObstacleId(o)));
                }
            }
            previous = c;
            c = nb;
            steps += 1;
            if steps > limit {
                break;
            }
        }
        let c = w.mesh_cell[c as usize];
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
    pub(crate) fn push_cell(&self, c: u32, out: &mut Vec<WalkStep>) {
        let step = match self.mesh.kind[c as usize] {
            CellKind::Free => WalkStep::Region(RegionId(self.region_of[c as usize])),
            CellKind::Obstacle(o) => WalkStep::Obstacle(o),
        };
        if out.last() != Some(&step) {
            out.push(step);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{DecomposeOptions, bundled, decompose};

    /// A fresh cover walks without the index until its walks have visited as many cells as
    /// the mesh has, then builds it; forgetting the walks starts over. The answers are the same
    /// throughout (`tests/walk_differential.rs` checks that in depth).
    #[test]
    fn the_walk_index_is_built_once_direct_walks_have_paid_for_it() {
        let scene = bundled::load("maze-2d").unwrap().unwrap();
        let mut cover = decompose(&scene, &DecomposeOptions::default()).unwrap();
        let (lo, hi) = (cover.bounds.0, cover.bounds.1);
        let at = |t: f64| {
            [
                lo[0] + t * (hi[0] - lo[0]),
                lo[1] + (1.0 - t) * (hi[1] - lo[1]),
            ]
        };
        let (p, q) = (at(0.05), at(0.95));
        let first = cover.trace(&p, &q, 0).unwrap();
        assert!(
            cover.walks.index.get().is_none(),
            "one walk built the index"
        );
        let cells = cover.mesh.cells.len();
        let mut walks = 1;
        while cover.walks.index.get().is_none() {
            assert_eq!(cover.trace(&p, &q, 0).unwrap(), first);
            walks += 1;
            assert!(walks <= cells + 1, "the index was never built");
        }
        let steps = cover
            .trace_direct_into(&p, &q, 0, &mut Vec::new())
            .unwrap()
            .steps;
        // Built by the first walk after the direct ones reached the mesh's cell count.
        assert!((walks - 1) * steps >= cells);
        assert!((walks - 2) * steps < cells);
        assert_eq!(cover.trace(&p, &q, 0).unwrap(), first);
        cover.forget_walks();
        assert!(cover.walks.index.get().is_none());
        assert_eq!(cover.trace(&p, &q, 0).unwrap(), first);
    }
}
