//! [`DelaunayMesh3`]: a 3D Delaunay tetrahedralization that grows one point at a time, for
//! algorithms that refine a mesh by inserting points where it falls short (the joint cover's
//! conforming refinement), then freeze it into a [`Triangulation3`].

use crate::mesh3::{GHOST, Mesh3, NONE, Walk};
use crate::predicates::check_coordinate;
use crate::tri3::{Location3, Triangulation3, build_mesh, classify_inside};
use crate::{Error, MAX_POINTS, NO_NEIGHBOR, ValidationError};

/// What [`DelaunayMesh3::insert`] did with a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Insertion3 {
    /// The point became vertex `0` (its index in [`DelaunayMesh3::points`]).
    Vertex(u32),
    /// The point equals existing vertex `0`; nothing changed and the point was not stored.
    Duplicate(u32),
}

/// A mutable Delaunay tetrahedralization: build it from points, insert more points one at a
/// time, query its live tetrahedra and their neighbours, and compact it into a
/// [`Triangulation3`].
///
/// Tetrahedron ids are slots of the mutable mesh: an id stays valid (and means the same
/// tetrahedron) until an insertion destroys that tetrahedron, and freed slots are reused for
/// new tetrahedra. [`created`](Self::created) lists the tetrahedra made by the last insertion,
/// which is what a refinement loop needs to re-examine. Ids are *not* those of
/// [`to_triangulation`](Self::to_triangulation), which renumbers densely.
///
/// Because ties are broken by symbolic perturbation (see [`crate::predicates`]), the set of
/// tetrahedra after any sequence of insertions equals that of [`crate::delaunay_3d`] on the same
/// point set.
///
/// # Example
///
/// ```
/// use finer_triangulate::{DelaunayMesh3, Insertion3};
///
/// let cube: Vec<[f64; 3]> = (0..8)
///     .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64])
///     .collect();
/// let mut mesh = DelaunayMesh3::new(&cube)?;
/// assert_eq!(mesh.insert([0.5, 0.5, 0.5])?, Insertion3::Vertex(8));
/// assert_eq!(mesh.insert([1.0, 1.0, 1.0])?, Insertion3::Duplicate(7));
/// let t = mesh.to_triangulation();
/// t.validate()?;
/// assert_eq!(t.tetrahedra().len(), 12); // the centre joins all 12 hull triangles
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct DelaunayMesh3 {
    mesh: Mesh3,
    representative: Vec<u32>,
}

impl DelaunayMesh3 {
    /// The Delaunay tetrahedralization of `points` (as [`crate::delaunay_3d`]), ready for more
    /// insertions. Point indices are kept: vertex `i` is `points[i]`.
    ///
    /// # Errors
    ///
    /// As [`crate::delaunay_3d`].
    pub fn new(points: &[[f64; 3]]) -> Result<Self, Error> {
        let built = build_mesh(points)?;
        let representative = built.representative;
        let mut mesh = built.mesh;
        mesh.relabel(&built.order, points.to_vec());
        mesh.rebuild_vertex_map();
        mesh.set_track_vertices(true);
        Ok(DelaunayMesh3 {
            mesh,
            representative,
        })
    }

    /// Inserts point `p`, starting the point location at the last insertion.
    ///
    /// # Errors
    ///
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] for an unusable coordinate (`index` is the
    /// index the point would have had), [`Error::TooManyPoints`] or
    /// [`Error::TooManySimplices`] when ids would not fit 32 bits. The mesh is unchanged after an
    /// error.
    pub fn insert(&mut self, p: [f64; 3]) -> Result<Insertion3, Error> {
        self.insert_with_hint(p, NONE)
    }

    /// Inserts point `p`, starting the point location at tetrahedron `hint` (any value is
    /// accepted; a tetrahedron near `p` makes the location O(1)).
    ///
    /// # Errors
    ///
    /// As [`insert`](Self::insert).
    pub fn insert_with_hint(&mut self, p: [f64; 3], hint: u32) -> Result<Insertion3, Error> {
        let index = self.mesh.pts.len();
        for (axis, &value) in p.iter().enumerate() {
            match check_coordinate(value) {
                Ok(()) => {}
                Err(crate::predicates::CoordinateProblem::NotFinite) => {
                    return Err(Error::NonFinite { index, axis, value });
                }
                Err(crate::predicates::CoordinateProblem::OutOfRange) => {
                    return Err(Error::OutOfRange { index, axis, value });
                }
            }
        }
        if index >= MAX_POINTS {
            return Err(Error::TooManyPoints {
                count: index + 1,
                max: MAX_POINTS,
            });
        }
        let seed = match self.mesh.walk(&p, hint) {
            Walk::Inside(t) => {
                for v in self.mesh.tets[t as usize].v() {
                    if self.mesh.pts[v as usize] == p {
                        self.mesh.created.clear();
                        return Ok(Insertion3::Duplicate(v));
                    }
                }
                t
            }
            Walk::Outside(g) => g,
        };
        let i = self.mesh.push_point(p);
        if let Err(e) = self.mesh.insert_from_seed(i, seed) {
            self.mesh.pop_point();
            return Err(e);
        }
        self.representative.push(i);
        Ok(Insertion3::Vertex(i))
    }

    /// Removes vertex `v`: its point stays in [`points`](Self::points) (a later insertion of the
    /// same point makes a new vertex), and the tetrahedra around it are replaced by the
    /// Delaunay tetrahedra of the remaining points. [`created`](Self::created) lists the new
    /// tetrahedra; the rest of the mesh is unchanged.
    ///
    /// # Errors
    ///
    /// [`Error::NotAVertex`] if `v` is not a vertex (out of range, removed already, or a
    /// duplicate); [`Error::CannotRemove`] if the vertices around `v` lie in one plane (removing
    /// `v` would leave a flat hole, or fewer than four points spanning space);
    /// [`Error::TooManySimplices`]. The mesh is unchanged after an error.
    ///
    /// # Example
    ///
    /// ```
    /// use finer_triangulate::DelaunayMesh3;
    ///
    /// let mut cube: Vec<[f64; 3]> = (0..8)
    ///     .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64])
    ///     .collect();
    /// cube.push([0.5, 0.5, 0.5]);
    /// let mut mesh = DelaunayMesh3::new(&cube)?;
    /// assert_eq!(mesh.tetrahedron_count(), 12);
    /// mesh.remove(8)?;
    /// mesh.validate()?;
    /// assert!(mesh.tetrahedron_count() >= 5); // a cube needs at least five
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn remove(&mut self, v: u32) -> Result<(), Error> {
        if self.representative.get(v as usize) != Some(&v) {
            return Err(Error::NotAVertex { vertex: v });
        }
        self.mesh.remove_vertex(v)?;
        self.representative[v as usize] = NO_NEIGHBOR;
        Ok(())
    }

    /// Removes the vertices `vertices` at once (see [`remove`](Self::remove)): the hole their
    /// stars leave together is filled in one step, which is much faster than removing them one
    /// by one when their stars overlap (the samples of one surface). Repeats are ignored.
    ///
    /// # Errors
    ///
    /// As [`remove`](Self::remove), for the first vertex in the way; besides, several hull
    /// vertices whose neighbours left lie in a plane cannot be removed at once (remove them one
    /// by one). The mesh is unchanged after an error.
    pub fn remove_all(&mut self, vertices: &[u32]) -> Result<(), Error> {
        let mut list = vertices.to_vec();
        list.sort_unstable();
        list.dedup();
        for &v in &list {
            if self.representative.get(v as usize) != Some(&v) {
                return Err(Error::NotAVertex { vertex: v });
            }
        }
        self.mesh.remove_vertices(&list)?;
        for &v in &list {
            self.representative[v as usize] = NO_NEIGHBOR;
        }
        Ok(())
    }

    /// All points: vertices and the duplicates given to [`new`](Self::new), by index.
    pub fn points(&self) -> &[[f64; 3]] {
        &self.mesh.pts
    }

    /// The vertex standing for point `i` (`i` itself unless it was a duplicate in the input of
    /// [`new`](Self::new)); [`NO_NEIGHBOR`] once `i` was [`remove`](Self::remove)d (a duplicate
    /// of a removed vertex still names that vertex).
    ///
    /// # Panics
    ///
    /// If `i` is not an index into [`points`](Self::points).
    pub fn representative(&self, i: u32) -> u32 {
        self.representative[i as usize]
    }

    /// Number of live (finite) tetrahedra.
    pub fn tetrahedron_count(&self) -> usize {
        self.mesh.finite_count()
    }

    /// Number of hull facets.
    pub fn hull_facet_count(&self) -> usize {
        self.mesh.ghost_count()
    }

    /// One more than the largest tetrahedron id in use: ids are below this (for sizing arrays
    /// indexed by tetrahedron id).
    pub fn id_bound(&self) -> u32 {
        self.mesh.slots() as u32
    }

    /// The live tetrahedra with their ids, in increasing id order.
    pub fn tetrahedra(&self) -> impl Iterator<Item = (u32, [u32; 4])> + '_ {
        self.mesh
            .finite_tetrahedra()
            .map(|t| (t, self.mesh.tets[t as usize].v()))
    }

    /// The vertices of tetrahedron `t` (positively oriented), or `None` if `t` is not a live
    /// tetrahedron.
    pub fn tetrahedron(&self, t: u32) -> Option<[u32; 4]> {
        if self.is_tetrahedron(t) {
            Some(self.mesh.tets[t as usize].v())
        } else {
            None
        }
    }

    /// Whether `t` is the id of a live tetrahedron.
    pub fn is_tetrahedron(&self, t: u32) -> bool {
        self.mesh.is_alive(t) && !self.mesh.is_ghost(t)
    }

    /// The neighbours of tetrahedron `t` (entry `k` across the facet opposite vertex `k`;
    /// [`NO_NEIGHBOR`] on the hull), or `None` if `t` is not a live tetrahedron.
    pub fn neighbors(&self, t: u32) -> Option<[u32; 4]> {
        if !self.is_tetrahedron(t) {
            return None;
        }
        Some(self.mesh.tets[t as usize].n().map(|u| {
            let u = u >> 2;
            if self.mesh.is_ghost(u) {
                NO_NEIGHBOR
            } else {
                u
            }
        }))
    }

    /// A live tetrahedron incident to vertex `v`, or `None` if `v` is not a vertex (out of range,
    /// or a duplicate given to [`new`](Self::new)).
    pub fn vertex_tetrahedron(&self, v: u32) -> Option<u32> {
        let t = *self.mesh.vt.get(v as usize)?;
        if t == NONE || !self.mesh.is_alive(t) {
            return None;
        }
        if self.mesh.is_ghost(t) {
            // The finite tetrahedron under a ghost's hull facet has the same finite vertices.
            Some(self.mesh.tets[t as usize].n()[3] >> 2)
        } else {
            Some(t)
        }
    }

    /// The tetrahedra created by the last successful [`insert`](Self::insert) (empty after a
    /// duplicate). The rest of the mesh was left as it was.
    pub fn created(&self) -> impl Iterator<Item = u32> + '_ {
        self.mesh
            .created
            .iter()
            .copied()
            .filter(|&t| self.mesh.is_alive(t) && !self.mesh.is_ghost(t))
    }

    /// Starts recording which tetrahedron ids edits change (see
    /// [`take_edits`](Self::take_edits)); a recording already running starts again.
    pub fn record_edits(&mut self) {
        self.mesh.edits = Some(Vec::new());
    }

    /// The tetrahedron ids changed since [`record_edits`](Self::record_edits), ascending and
    /// without repeats, and stops recording: every id whose tetrahedron went, came, or both
    /// (a destroyed tetrahedron's id is reused for a new one). Ids not in the list hold the
    /// same tetrahedron as when recording began; hull ghosts count too, so some listed ids
    /// are neither [`tetrahedron`](Self::tetrahedron)s before nor after. Empty when nothing
    /// was recorded.
    ///
    /// # Example
    ///
    /// ```
    /// use finer_triangulate::DelaunayMesh3;
    ///
    /// let cube: Vec<[f64; 3]> = (0..8)
    ///     .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64])
    ///     .collect();
    /// let mut mesh = DelaunayMesh3::new(&cube)?;
    /// let before: Vec<(u32, [u32; 4])> = mesh.tetrahedra().collect();
    /// mesh.record_edits();
    /// mesh.insert([0.5, 0.5, 0.5])?;
    /// let edits = mesh.take_edits();
    /// // Every tetrahedron that is not where it was is listed.
    /// for (t, v) in &before {
    ///     assert!(mesh.tetrahedron(*t) == Some(*v) || edits.binary_search(t).is_ok());
    /// }
    /// assert!(mesh.created().all(|t| edits.binary_search(&t).is_ok()));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn take_edits(&mut self) -> Vec<u32> {
        let mut edits = self.mesh.edits.take().unwrap_or_default();
        edits.sort_unstable();
        edits.dedup();
        edits
    }

    /// Locates `p` by walking from tetrahedron `hint` (any value is accepted). Ids in the answer
    /// are this mesh's tetrahedron ids.
    pub fn locate(&self, p: [f64; 3], hint: u32) -> Location3 {
        let mut rng = (p[0].to_bits() ^ p[1].to_bits().rotate_left(21)) as u32 | 1;
        match self.mesh.walk_with(&p, hint, &mut rng) {
            Walk::Inside(t) => {
                let v = self.mesh.tets[t as usize].v();
                let q = v.map(|x| &self.mesh.pts[x as usize]);
                classify_inside(t, v, q, &p)
            }
            Walk::Outside(g) => {
                let inner = self.mesh.tets[g as usize].n()[3];
                Location3::Outside {
                    tetrahedron: inner >> 2,
                    facet: (inner & 3) as u8,
                }
            }
        }
    }

    /// The hull facets as `(tetrahedron, facet)` pairs.
    pub fn hull_facets(&self) -> impl Iterator<Item = (u32, u8)> + '_ {
        self.mesh.ghost_tetrahedra().map(|g| {
            let inner = self.mesh.tets[g as usize].n()[3];
            debug_assert_eq!(self.mesh.tets[g as usize].v()[3], GHOST);
            (inner >> 2, (inner & 3) as u8)
        })
    }

    /// A compact [`Triangulation3`] of the current mesh (tetrahedra renumbered densely, in
    /// increasing order of their ids here).
    pub fn to_triangulation(&self) -> Triangulation3 {
        Triangulation3::from_mesh(
            &self.mesh,
            None,
            self.mesh.pts.clone(),
            &self.representative,
        )
    }

    /// Checks every invariant of the current mesh ([`Triangulation3::validate`] of
    /// [`to_triangulation`](Self::to_triangulation)).
    ///
    /// # Errors
    ///
    /// The first violated invariant, described.
    pub fn validate(&self) -> Result<(), ValidationError> {
        self.to_triangulation().validate()
    }
}
