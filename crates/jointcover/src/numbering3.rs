//! Keeping a 3D cell mesh in the canonical numbering of [`crate::canonical::canonical_spatial`]
//! while its tetrahedralization is edited, without sorting it again: the 3D form of
//! [`crate::numbering`].
//!
//! Points are ordered by their coordinates and tetrahedra by their evenly permuted vertex
//! lists, which is the order of those vertices' coordinates; kept points and tetrahedra keep
//! their relative order through an edit, so their new numbers follow by a merge
//! ([`Renumbering`]), and the new ones are placed by binary search on coordinates.

use finer_triangulate::{DelaunayMesh3, NO_NEIGHBOR};
use rayon::prelude::*;

use crate::canonical::{
    Renumbering, point_key3, smallest_even_permutation, tetrahedron_coordinate_key,
};
use crate::mesh::{CellKind, CellMesh, NONE};
use crate::numbering::{Numbering, renumber_neighbors};
use crate::scene::ObstacleId;

/// One edit of the tetrahedralization, as [`Numbering::update_spatial`] needs it.
pub(crate) struct SpatialEdit<'a> {
    /// The tetrahedralization after the edit.
    pub(crate) mesh: &'a DelaunayMesh3,
    /// Owners of each vertex after the edit.
    pub(crate) owners: &'a [Vec<ObstacleId>],
    /// Tetrahedron ids the edit changed ([`DelaunayMesh3::take_edits`]).
    pub(crate) changed: &'a [u32],
    /// Vertices removed.
    pub(crate) removed_vertices: &'a [u32],
    /// Vertices inserted.
    pub(crate) inserted_vertices: &'a [u32],
    /// Kept vertices whose owner lists may have changed.
    pub(crate) owner_changed: &'a [u32],
}

/// A new cell: its coordinate key, tetrahedron id and vertex permutation.
struct NewCell {
    key: [(u64, u64, u64); 4],
    slot: u32,
    permutation: [usize; 4],
}

impl Numbering {
    /// Brings `mesh` up to date with an edit of its tetrahedralization, in canonical
    /// numbering: exactly the mesh `canonical_spatial` would give, the new cells' kinds from
    /// `kind_of` (of their vertices' coordinates). Returns the cells' and the points'
    /// renumberings (their `inserted_at` are the new cells and points).
    pub(crate) fn update_spatial(
        &mut self,
        mesh: &mut CellMesh,
        e: &SpatialEdit<'_>,
        kind_of: impl Fn(&[[f64; 3]; 4]) -> CellKind + Sync,
    ) -> (Renumbering, Renumbering) {
        let old_points = mesh.points.len();
        let coordinates = e.mesh.points();

        // Points that go and come.
        let removed_points = self.forget_vertices(e.removed_vertices);
        let mut inserted: Vec<((u64, u64, u64), u32)> = e
            .inserted_vertices
            .iter()
            .map(|&v| (point_key3(&coordinates[v as usize]), v))
            .collect();
        inserted.sort_unstable();
        let before: Vec<u32> = inserted
            .iter()
            .map(|&(k, _)| mesh.points.partition_point(|p| point_key3(p) < k) as u32)
            .collect();
        let points = Renumbering::new(old_points, &removed_points, &before);

        // Cells that go and come (placed among the old cells by coordinates, while the old
        // points are still there).
        let removed_cells = self.forget_slots(e.changed);
        let mut fresh: Vec<NewCell> = e
            .changed
            .iter()
            .filter_map(|&t| {
                let v = e.mesh.tetrahedron(t)?;
                let keys = v.map(|x| point_key3(&coordinates[x as usize]));
                let permutation = smallest_even_permutation(keys);
                Some(NewCell {
                    key: permutation.map(|k| keys[k]),
                    slot: t,
                    permutation,
                })
            })
            .collect();
        fresh.sort_unstable_by_key(|f| f.key);
        let before: Vec<u32> = fresh
            .par_iter()
            .map(|f| {
                mesh.cells
                    .partition_point(|c| tetrahedron_coordinate_key(&mesh.points, c) < f.key)
                    as u32
            })
            .collect();
        let cells = Renumbering::new(mesh.cells.len(), &removed_cells, &before);

        // Renumber what is kept, then splice in what is new.
        renumber_neighbors(mesh, &cells);
        if points.keeps_length() {
            // A cell's first vertex is its smallest: cells from the first one whose first
            // vertex is past the window hold no vertex in it.
            let end = points.old_changed().end as u32;
            let last = mesh.cells.partition_point(|c| c[0] < end);
            points.apply_all(mesh.cells[..last].as_flattened_mut());
        } else {
            points.apply_all(mesh.cells.as_flattened_mut());
        }
        points.splice(
            &mut mesh.points,
            inserted
                .iter()
                .map(|&(_, v)| coordinates[v as usize])
                .collect(),
            || [0.0; 3],
        );
        self.splice_vertices(
            &points,
            inserted.iter().map(|&(_, v)| v).collect(),
            coordinates.len(),
        );
        self.update_owners(mesh, &points, old_points, e.owner_changed, |v| {
            e.owners.get(v).map_or(&[][..], |o| o.as_slice())
        });

        self.splice_slots(
            &cells,
            fresh.iter().map(|f| f.slot).collect(),
            e.mesh.id_bound() as usize,
        );
        let built: Vec<([u32; 4], [u32; 4], CellKind)> = fresh
            .par_iter()
            .map(|f| {
                let v = e.mesh.tetrahedron(f.slot).unwrap_or([0; 4]);
                let nb = e.mesh.neighbors(f.slot).unwrap_or([NO_NEIGHBOR; 4]);
                let cell_of = |u: u32| {
                    if u == NO_NEIGHBOR {
                        NONE
                    } else {
                        self.cell_of_slot[u as usize]
                    }
                };
                let corners = v.map(|x| coordinates[x as usize]);
                (
                    f.permutation.map(|k| self.point_of_vertex[v[k] as usize]),
                    f.permutation.map(|k| cell_of(nb[k])),
                    kind_of(&corners),
                )
            })
            .collect();
        let mut new_vertices = Vec::with_capacity(built.len());
        let mut new_neighbors = Vec::with_capacity(built.len());
        let mut new_kinds = Vec::with_capacity(built.len());
        for (v, nb, kind) in built {
            new_vertices.push(v);
            new_neighbors.push(nb);
            new_kinds.push(kind);
        }
        cells.splice(&mut mesh.cells, new_vertices, || [NONE; 4]);
        cells.splice(&mut mesh.neighbors, new_neighbors, || [NONE; 4]);
        cells.splice(&mut mesh.kind, new_kinds, || CellKind::Free);
        self.link_new_cells(mesh, &cells, e.changed);
        (cells, points)
    }
}
