//! A constrained Delaunay triangulation that can be edited: points and segments inserted and
//! removed one at a time, with a log of the triangle slots each edit touched.
//!
//! The perturbed constrained Delaunay triangulation of a point set and segment set is unique,
//! so after any sequence of edits the triangles are exactly those a fresh
//! [`crate::constrained_delaunay_2d`] of the current points and segments would give (only the
//! slot numbering differs). The joint cover uses this to move, add and remove obstacles without
//! rebuilding.

use crate::mesh2::{GHOST, Inserted, Mesh2, NONE, Obstruction, RemoveVertex, next, prev};
use crate::predicates::orient2d;
use crate::tri2::{Built, Triangulation2, build_mesh};
use crate::{Error, NO_NEIGHBOR};

/// Why an edit was refused (the triangulation is unchanged).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EditError {
    /// The vertex id is not a vertex.
    #[error("{0} is not a vertex")]
    NotAVertex(u32),
    /// Removing this vertex would change the convex hull's shape.
    #[error("vertex {0} is a corner of the convex hull")]
    HullCorner(u32),
    /// The segment passes through a vertex or crosses a constrained edge (insert the pieces
    /// separately).
    #[error("segment ({0}, {1}) passes through a vertex or crosses a constraint")]
    Obstructed(u32, u32),
    /// The point is outside the convex hull (editable triangulations keep their hull).
    #[error("point ({0}, {1}) is outside the convex hull")]
    OutsideHull(f64, f64),
    /// A coordinate the exact predicates cannot use.
    #[error("point ({0}, {1}) has an unusable coordinate")]
    BadCoordinate(f64, f64),
}

/// An editable constrained Delaunay triangulation (see the module documentation).
#[derive(Debug, Clone)]
pub struct DynamicCdt2 {
    mesh: Mesh2,
}

impl DynamicCdt2 {
    /// The constrained Delaunay triangulation of `points` with `segments` (pairs of indices into
    /// `points`; they must not cross each other or pass through points). Returns it with the
    /// vertex id of every input point (duplicates share one).
    ///
    /// # Errors
    /// As [`crate::delaunay_2d`]; [`Error::BadConstraint`] for a bad segment,
    /// [`Error::TangledConstraints`] for segments that cross or pass through a point.
    pub fn new(points: &[[f64; 2]], segments: &[[u32; 2]]) -> Result<(Self, Vec<u32>), Error> {
        for (index, &[a, b]) in segments.iter().enumerate() {
            if a as usize >= points.len() || b as usize >= points.len() {
                return Err(Error::BadConstraint {
                    index,
                    a,
                    b,
                    problem: "end point index out of range",
                });
            }
        }
        let Built {
            mesh,
            representative,
            to_input,
        } = build_mesh(points)?;
        let mut to_internal = vec![0u32; to_input.len()];
        for (k, &i) in to_input.iter().enumerate() {
            to_internal[i as usize] = k as u32;
        }
        let ids: Vec<u32> = (0..points.len())
            .map(|i| to_internal[representative[i] as usize])
            .collect();
        let mut cdt = DynamicCdt2 { mesh };
        for (index, &[a, b]) in segments.iter().enumerate() {
            let (a, b) = (ids[a as usize], ids[b as usize]);
            if a == b {
                return Err(Error::BadConstraint {
                    index,
                    a,
                    b,
                    problem: "both ends are the same point",
                });
            }
            cdt.insert_segment(a, b)
                .map_err(|_| Error::TangledConstraints { index })?;
        }
        Ok((cdt, ids))
    }

    /// Starts (or restarts) logging the slots edits touch; see [`Self::take_changes`].
    pub fn track_changes(&mut self) {
        self.mesh.dirty = Some(Vec::new());
    }

    /// The triangle slots created, destroyed or changed since tracking started or the last call,
    /// sorted and without repeats. Look each up with [`Self::triangle`]: `None` means it is gone.
    pub fn take_changes(&mut self) -> Vec<u32> {
        let mut d = match self.mesh.dirty.as_mut() {
            Some(d) => std::mem::take(d),
            None => Vec::new(),
        };
        d.sort_unstable();
        d.dedup();
        d
    }

    /// The coordinates of vertex `v`.
    pub fn point(&self, v: u32) -> [f64; 2] {
        self.mesh.pts[v as usize]
    }

    /// Number of points ever added (vertex ids are below this; removed ones keep their id).
    pub fn point_count(&self) -> usize {
        self.mesh.pts.len()
    }

    /// Whether `v` is currently a vertex.
    pub fn is_vertex(&self, v: u32) -> bool {
        (v as usize) < self.mesh.vt.len() && self.mesh.vt[v as usize] != NONE
    }

    /// Number of triangle slots (live or free): slot ids are below this.
    pub fn slot_count(&self) -> usize {
        self.mesh.slots()
    }

    /// The counter-clockwise vertices of the finite triangle in slot `t`, or `None` for a free
    /// slot or a triangle outside the hull.
    pub fn triangle(&self, t: u32) -> Option<[u32; 3]> {
        if (t as usize) < self.mesh.slots() && self.mesh.is_alive(t) && !self.mesh.is_ghost(t) {
            Some(self.mesh.tri[t as usize].v)
        } else {
            None
        }
    }

    /// Neighbours of finite triangle `t` across its edges (edge `k` opposite vertex `k`),
    /// [`NO_NEIGHBOR`] across the hull.
    pub fn neighbors(&self, t: u32) -> [u32; 3] {
        self.mesh.tri[t as usize].n.map(|u| {
            if u == NONE || self.mesh.is_ghost(u) {
                NO_NEIGHBOR
            } else {
                u
            }
        })
    }

    /// Whether edge `k` of triangle `t` is constrained.
    pub fn is_constrained(&self, t: u32, k: usize) -> bool {
        self.mesh.tri[t as usize].c & (1 << k) != 0
    }

    /// The finite triangle with directed edge `a → b` (counter-clockwise) and the edge's index.
    pub fn edge(&self, a: u32, b: u32) -> Option<(u32, usize)> {
        if !self.is_vertex(a) || !self.is_vertex(b) {
            return None;
        }
        self.mesh
            .find_edge(a, b)
            .filter(|&(t, _)| !self.mesh.is_ghost(t))
    }

    /// Live finite triangle slots, ascending.
    pub fn triangles(&self) -> impl Iterator<Item = u32> + '_ {
        self.mesh.finite_triangles()
    }

    /// Inserts a point inside the hull; returns its vertex id (an existing vertex's id if the
    /// point coincides with one).
    ///
    /// # Errors
    /// The point is outside the convex hull or has an unusable coordinate.
    pub fn insert_point(&mut self, p: [f64; 2]) -> Result<u32, EditError> {
        if p.iter()
            .any(|&x| crate::predicates::check_coordinate(x).is_err())
        {
            return Err(EditError::BadCoordinate(p[0], p[1]));
        }
        if let crate::mesh2::Walk::Outside(_) = self.mesh.walk(&p, NONE) {
            return Err(EditError::OutsideHull(p[0], p[1]));
        }
        let i = self.mesh.push_point(p);
        match self.mesh.insert(i) {
            Inserted::New => Ok(i),
            Inserted::Duplicate(v) => {
                self.mesh.pop_point();
                Ok(v)
            }
        }
    }

    /// Removes vertex `v` and every constraint ending at it.
    ///
    /// # Errors
    /// `v` is not a vertex, or is a corner of the hull.
    pub fn remove_point(&mut self, v: u32) -> Result<(), EditError> {
        if !self.is_vertex(v) {
            return Err(EditError::NotAVertex(v));
        }
        let constrained: Vec<(u32, usize)> = self
            .mesh
            .star(v)
            .filter_map(|t| {
                let k = self.mesh.index_of(t, v);
                let c = self.mesh.tri[t as usize].c;
                // Edge (v, next) is opposite prev(k); edge (prev, v) opposite next(k).
                (c & (1 << prev(k)) != 0).then_some((t, prev(k)))
            })
            .collect();
        // Check removability before changing anything.
        let on_hull = self.mesh.star(v).any(|t| self.mesh.is_ghost(t));
        if on_hull {
            let link: Vec<u32> = self
                .mesh
                .star(v)
                .map(|t| {
                    let k = self.mesh.index_of(t, v);
                    self.mesh.tri[t as usize].v[next(k)]
                })
                .collect();
            let g = link.iter().position(|&x| x == GHOST).unwrap_or(0);
            let n = link.len();
            let (before, after) = (link[(g + n - 1) % n], link[(g + 1) % n]);
            let collinear = before != GHOST
                && after != GHOST
                && orient2d(
                    self.mesh.point(after),
                    self.mesh.point(v),
                    self.mesh.point(before),
                ) == 0.0;
            if !collinear {
                return Err(EditError::HullCorner(v));
            }
        }
        for (t, k) in constrained {
            self.mesh.unmark_edge(t, k);
        }
        self.mesh.remove_vertex(v).map_err(|e| match e {
            RemoveVertex::NotAVertex | RemoveVertex::Constrained => EditError::NotAVertex(v),
            RemoveVertex::HullCorner => EditError::HullCorner(v),
        })
    }

    /// Forces the segment `(a, b)` to be a constrained edge.
    ///
    /// # Errors
    /// A vertex lies on the open segment or it crosses a constrained edge; or an end is not a
    /// vertex.
    pub fn insert_segment(&mut self, a: u32, b: u32) -> Result<(), EditError> {
        if !self.is_vertex(a) {
            return Err(EditError::NotAVertex(a));
        }
        if !self.is_vertex(b) {
            return Err(EditError::NotAVertex(b));
        }
        if let Some((t, k)) = self
            .mesh
            .find_edge(a, b)
            .or_else(|| self.mesh.find_edge(b, a))
        {
            self.mesh.mark_edge(t, k);
            return Ok(());
        }
        let crossed = self.trace(a, b).ok_or(EditError::Obstructed(a, b))?;
        self.mesh.force_edge(a, b, &crossed);
        Ok(())
    }

    /// Removes the constraint on edge `(a, b)`, restoring the Delaunay property around it.
    /// Returns false if there was no such constrained edge.
    pub fn remove_segment(&mut self, a: u32, b: u32) -> bool {
        if !self.is_vertex(a) || !self.is_vertex(b) {
            return false;
        }
        let Some((t, k)) = self
            .mesh
            .find_edge(a, b)
            .or_else(|| self.mesh.find_edge(b, a))
        else {
            return false;
        };
        if self.mesh.tri[t as usize].c & (1 << k) == 0 {
            return false;
        }
        self.mesh.unmark_edge(t, k);
        self.mesh.legalize(vec![(a, b)]);
        true
    }

    /// The triangles the open segment `a → b` crosses, in order, if it meets no vertex and no
    /// constrained edge on the way.
    fn trace(&self, a: u32, b: u32) -> Option<Vec<u32>> {
        match self.mesh.walk_segment(a, b, |_| false) {
            (crossed, Obstruction::Vertex(v)) if v == b && !crossed.is_empty() => Some(crossed),
            _ => None,
        }
    }

    /// The triangulation as a compact [`Triangulation2`] (vertex ids become point indices; the
    /// points of removed vertices stay in the point list but in no triangle).
    pub fn to_triangulation(&self) -> Triangulation2 {
        let n = self.mesh.pts.len() as u32;
        let built = Built {
            mesh: self.mesh.clone(),
            representative: (0..n).collect(),
            to_input: (0..n).collect(),
        };
        Triangulation2::from_built(built)
    }

    /// Checks the combinatorial invariants and the constrained Delaunay property (for tests).
    ///
    /// # Errors
    /// The first violated invariant, described.
    pub fn validate(&self) -> Result<(), crate::ValidationError> {
        let t = self.to_triangulation();
        // Removed vertices' points are in no triangle: validate the triangles only.
        let used: std::collections::BTreeSet<u32> =
            t.triangles().iter().flatten().copied().collect();
        for v in 0..self.mesh.pts.len() as u32 {
            if self.is_vertex(v) != used.contains(&v) {
                return Err(crate::ValidationError(format!(
                    "vertex {v}: listed as {} a vertex",
                    if self.is_vertex(v) { "" } else { "not" }
                )));
            }
        }
        t.validate_triangles()
    }
}
