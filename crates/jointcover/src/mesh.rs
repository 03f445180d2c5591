//! The cell mesh the joint cover is built on: the triangles (2D) or tetrahedra (3D) of the
//! boundary samples' (constrained) Delaunay triangulation, each marked free or inside an
//! obstacle, with the obstacles each vertex lies on.
//!
//! One type serves both dimensions (`dim` is 2 or 3; a triangle's fourth vertex and neighbour
//! are [`NONE`]), so the region flood fill, portals and contractibility checks are written once.

use crate::scene::ObstacleId;

/// Marks a missing vertex (the fourth corner of a 2D cell) or neighbour (across the hull).
pub const NONE: u32 = u32::MAX;

/// What occupies a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellKind {
    /// Free space.
    Free,
    /// Inside this obstacle.
    Obstacle(ObstacleId),
}

/// Triangles or tetrahedra covering the workspace box.
#[derive(Debug, Clone)]
pub struct CellMesh {
    /// 2 or 3.
    pub dim: usize,
    /// Vertex coordinates (z = 0 in 2D).
    pub points: Vec<[f64; 3]>,
    /// Cells: 3 (2D, the fourth entry [`NONE`]) or 4 vertex indices, positively oriented.
    pub cells: Vec<[u32; 4]>,
    /// `neighbors[c][k]` is the cell across the face opposite vertex `k`, or [`NONE`].
    pub neighbors: Vec<[u32; 4]>,
    /// What each cell is.
    pub kind: Vec<CellKind>,
    /// Offsets into [`Self::owner_ids`]: the obstacles of point `i` are
    /// `owner_ids[owner_start[i]..owner_start[i + 1]]`, sorted.
    pub owner_start: Vec<u32>,
    /// Concatenated sorted owner lists.
    pub owner_ids: Vec<ObstacleId>,
}

impl CellMesh {
    /// A mesh of no cells.
    pub(crate) fn empty(dim: usize) -> Self {
        CellMesh {
            dim,
            points: Vec::new(),
            cells: Vec::new(),
            neighbors: Vec::new(),
            kind: Vec::new(),
            owner_start: vec![0],
            owner_ids: Vec::new(),
        }
    }

    /// Number of vertices per cell (3 or 4).
    #[inline]
    pub fn arity(&self) -> usize {
        self.dim + 1
    }

    /// The obstacles (walls included) whose boundary point `i` lies on, sorted.
    #[inline]
    pub fn owners(&self, i: u32) -> &[ObstacleId] {
        let s = self.owner_start[i as usize] as usize;
        let e = self.owner_start[i as usize + 1] as usize;
        &self.owner_ids[s..e]
    }

    /// The vertices of cell `c` (3 or 4 of them).
    #[inline]
    pub fn vertices(&self, c: u32) -> &[u32] {
        &self.cells[c as usize][..self.arity()]
    }

    /// The face of cell `c` opposite its vertex `k`, as vertex ids (2 or 3).
    pub fn face(&self, c: u32, k: usize) -> Vec<u32> {
        let (f, n) = self.face_array(c, k);
        f[..n].to_vec()
    }

    /// The face of cell `c` opposite its vertex `k`: its vertices and their number (2 or 3).
    #[inline]
    pub fn face_array(&self, c: u32, k: usize) -> ([u32; 3], usize) {
        let mut f = [NONE; 3];
        let mut n = 0;
        for (j, &v) in self.vertices(c).iter().enumerate() {
            if j != k {
                f[n] = v;
                n += 1;
            }
        }
        (f, n)
    }

    /// Whether cell `c` is free space.
    #[inline]
    pub fn is_free(&self, c: u32) -> bool {
        self.kind[c as usize] == CellKind::Free
    }

    /// One step of a walk around edge `(a, b)` of 3D cell `current`: the face of `current`
    /// holding the edge that does not lead back to `previous` ([`NONE`] at the start), as its
    /// index (the opposite vertex's position) and the cell across it ([`NONE`] beyond the box).
    pub(crate) fn fan_step(
        &self,
        current: u32,
        previous: u32,
        a: u32,
        b: u32,
    ) -> Option<(usize, u32)> {
        let v = self.vertices(current);
        (0..4)
            .filter(|&k| v[k] != a && v[k] != b)
            .map(|k| (k, self.neighbors[current as usize][k]))
            .find(|&(_, nb)| previous == NONE || nb != previous)
    }

    /// Whether edge `(a, b)` of free 3D cell `c` lies in the interior of free space: the cells
    /// around it close up and are all free (not on an obstacle surface, not on the box).
    pub(crate) fn edge_is_free(&self, c: u32, a: u32, b: u32) -> bool {
        let (mut current, mut previous) = (c, NONE);
        // A fan has at most as many cells as the mesh; the bound only guards a broken one.
        for _ in 0..self.cells.len() {
            let Some((_, nb)) = self.fan_step(current, previous, a, b) else {
                return false;
            };
            if nb == NONE || !self.is_free(nb) {
                return false;
            }
            previous = current;
            current = nb;
            if current == c {
                return true;
            }
        }
        false
    }

    /// Area (2D) or volume (3D) of cell `c`.
    pub fn measure(&self, c: u32) -> f64 {
        let v = self.vertices(c);
        let p = |i: usize| self.points[v[i] as usize];
        if self.dim == 2 {
            let (a, b, c) = (p(0), p(1), p(2));
            0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])).abs()
        } else {
            let (a, b, c, d) = (p(0), p(1), p(2), p(3));
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let x = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
            let det = u[0] * (w[1] * x[2] - w[2] * x[1]) - u[1] * (w[0] * x[2] - w[2] * x[0])
                + u[2] * (w[0] * x[1] - w[1] * x[0]);
            det.abs() / 6.0
        }
    }

    /// Centroid of cell `c`.
    pub fn centroid(&self, c: u32) -> [f64; 3] {
        let v = self.vertices(c);
        let mut s = [0.0; 3];
        for &i in v {
            for k in 0..3 {
                s[k] += self.points[i as usize][k];
            }
        }
        s.map(|x| x / v.len() as f64)
    }

    /// The sorted union of the owners of cell `c`'s vertices: its adjacency set (the obstacles it
    /// is adjacent to, in the paper's Algorithm `algorithm:joint-cover`).
    pub fn adjacency_set(&self, c: u32) -> Vec<ObstacleId> {
        let mut set = Vec::new();
        self.adjacency_set_into(c, &mut set);
        set
    }

    /// [`Self::adjacency_set`] into a reused buffer.
    pub fn adjacency_set_into(&self, c: u32, set: &mut Vec<ObstacleId>) {
        set.clear();
        for &v in self.vertices(c) {
            set.extend_from_slice(self.owners(v));
        }
        set.sort_unstable();
        set.dedup();
    }

    /// Builds the owner arrays from one list per point.
    pub(crate) fn pack_owners<L: AsRef<[ObstacleId]>>(lists: &[L]) -> (Vec<u32>, Vec<ObstacleId>) {
        let mut start = Vec::with_capacity(lists.len() + 1);
        let mut ids = Vec::new();
        start.push(0);
        for l in lists {
            ids.extend_from_slice(l.as_ref());
            start.push(ids.len() as u32);
        }
        (start, ids)
    }

    /// The index of the face of `nb` shared with its neighbour `c`.
    #[inline]
    pub fn back_index(&self, nb: u32, c: u32) -> usize {
        self.neighbors[nb as usize][..self.arity()]
            .iter()
            .position(|&x| x == c)
            .unwrap_or(0)
    }

    /// Sets `value` for face `k` of cell `c` in a per-face table, on both of its sides (the
    /// neighbour's too, if there is one).
    #[inline]
    pub(crate) fn set_on_both_sides(
        &self,
        per_face: &mut [[u32; 4]],
        c: u32,
        k: usize,
        value: u32,
    ) {
        per_face[c as usize][k] = value;
        let nb = self.neighbors[c as usize][k];
        if nb != NONE {
            per_face[nb as usize][self.back_index(nb, c)] = value;
        }
    }
}
