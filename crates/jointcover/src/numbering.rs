//! Keeping a 2D cell mesh in the canonical numbering of [`crate::canonical`] while its
//! triangulation is edited, without sorting it again.
//!
//! The canonical numbering orders points lexicographically by coordinates and cells by their
//! (rotated) vertex numbers, which is the lexicographic order of their vertices' coordinates.
//! An edit deletes some points and cells and inserts others; the kept ones keep their relative
//! order, so their new numbers follow by a merge ([`Renumbering`]): numbers below the first
//! change stay, numbers past the last change move by the difference in counts, and only the
//! window in between is looked up. New points and cells are placed by binary search on
//! coordinates, which order old and new entries alike.

use finer_triangulate::{DynamicCdt2, NO_NEIGHBOR};
use smallvec::SmallVec;

use crate::canonical::{Renumbering, cell_coordinate_key, point_key};
use crate::cover::{JointCover, PhaseClock};
use crate::mesh::{CellKind, CellMesh, NONE};
use crate::scene::ObstacleId;

/// The correspondence between a [`DynamicCdt2`]'s vertex ids and triangle slots and the
/// canonical numbers of the cover's points and cells.
#[derive(Debug, Clone, Default)]
pub(crate) struct Numbering {
    /// Point number of each triangulation vertex ([`NONE`] for removed vertices).
    pub(crate) point_of_vertex: Vec<u32>,
    /// Triangulation vertex of each point.
    pub(crate) vertex_of_point: Vec<u32>,
    /// Cell number of each triangle slot ([`NONE`] for free slots and hull ghosts).
    pub(crate) cell_of_slot: Vec<u32>,
    /// Triangle slot of each cell.
    pub(crate) slot_of_cell: Vec<u32>,
}

/// One edit of the triangulation, as [`Numbering::update`] needs it.
pub(crate) struct TriangulationEdit<'a> {
    /// The triangulation after the edit.
    pub(crate) cdt: &'a DynamicCdt2,
    /// Owners of each vertex after the edit.
    pub(crate) owners: &'a [SmallVec<[ObstacleId; 2]>],
    /// What fills each triangle slot after the edit.
    pub(crate) kind: &'a [CellKind],
    /// Slots created, destroyed or changed (sorted): their old cells go, their triangles (if
    /// live) come as new cells.
    pub(crate) changed: &'a [u32],
    /// Vertices removed.
    pub(crate) removed_vertices: &'a [u32],
    /// Vertices inserted.
    pub(crate) inserted_vertices: &'a [u32],
    /// Kept vertices whose owner lists changed.
    pub(crate) owner_changed: &'a [u32],
}

/// What [`Numbering::update`] did to the cells.
pub(crate) struct MeshDelta {
    /// Old cell numbers to new; its `inserted_at` are the new cells, ascending.
    pub(crate) cells: Renumbering,
    /// Old region ids of the free cells that went, sorted, without repeats.
    pub(crate) removed_regions: Vec<u32>,
}

/// A new cell: its coordinate key, slot and rotation (index of its first vertex in the slot).
struct NewCell {
    key: [(u64, u64); 3],
    slot: u32,
    rotation: usize,
}

impl Numbering {
    /// The numbering of a canonical mesh built from a triangulation: `vertex_of_point` and
    /// `slot_of_cell` give the vertex and slot behind each point and cell.
    pub(crate) fn from_parts(
        vertex_count: usize,
        slot_count: usize,
        vertex_of_point: Vec<u32>,
        slot_of_cell: Vec<u32>,
    ) -> Self {
        let mut point_of_vertex = vec![NONE; vertex_count];
        for (i, &v) in vertex_of_point.iter().enumerate() {
            point_of_vertex[v as usize] = i as u32;
        }
        let mut cell_of_slot = vec![NONE; slot_count];
        for (c, &t) in slot_of_cell.iter().enumerate() {
            cell_of_slot[t as usize] = c as u32;
        }
        Numbering {
            point_of_vertex,
            vertex_of_point,
            cell_of_slot,
            slot_of_cell,
        }
    }

    /// Brings `cover`'s mesh (and the per-cell arrays `region_of` and `face_portal`, whose new
    /// entries are [`NONE`]) up to date with an edit of the triangulation, in canonical
    /// numbering: exactly the mesh [`crate::canonical::canonical_planar`] would give.
    pub(crate) fn update(
        &mut self,
        cover: &mut JointCover,
        e: &TriangulationEdit<'_>,
        clock: &mut PhaseClock,
    ) -> MeshDelta {
        let mesh = &mut cover.mesh;
        let old_points = mesh.points.len();

        // Points that go and come.
        let removed_points = self.forget_vertices(e.removed_vertices);
        let coordinates = |v: u32| {
            let p = e.cdt.point(v);
            [p[0], p[1], 0.0]
        };
        let mut inserted: Vec<((u64, u64), u32)> = e
            .inserted_vertices
            .iter()
            .map(|&v| (point_key(&coordinates(v)), v))
            .collect();
        inserted.sort_unstable();
        let before: Vec<u32> = inserted
            .iter()
            .map(|&(k, _)| mesh.points.partition_point(|p| point_key(p) < k) as u32)
            .collect();
        let points = Renumbering::new(old_points, &removed_points, &before);

        // Cells that go and come (placed among the old cells by coordinates, while the old
        // points are still there).
        let removed_cells = self.forget_slots(e.changed);
        let mut removed_regions: Vec<u32> = removed_cells
            .iter()
            .map(|&c| cover.region_of[c as usize])
            .filter(|&r| r != NONE)
            .collect();
        removed_regions.sort_unstable();
        removed_regions.dedup();
        let mut fresh: Vec<NewCell> = e
            .changed
            .iter()
            .filter_map(|&t| {
                let v = e.cdt.triangle(t)?;
                let keys = v.map(|x| point_key(&coordinates(x)));
                let rotation = (0..3).min_by_key(|&k| keys[k]).unwrap_or(0);
                Some(NewCell {
                    key: [0, 1, 2].map(|k| keys[(rotation + k) % 3]),
                    slot: t,
                    rotation,
                })
            })
            .collect();
        fresh.sort_unstable_by_key(|f| f.key);
        let before: Vec<u32> = fresh
            .iter()
            .map(|f| {
                mesh.cells
                    .partition_point(|c| cell_coordinate_key(&mesh.points, &c[..3]) < f.key)
                    as u32
            })
            .collect();
        let cells = Renumbering::new(mesh.cells.len(), &removed_cells, &before);

        clock.lap("numbering: placing new points and cells");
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
        clock.lap("numbering: renumbering kept cells");
        points.splice(
            &mut mesh.points,
            inserted.iter().map(|&(_, v)| coordinates(v)).collect(),
            || [0.0; 3],
        );
        self.splice_vertices(
            &points,
            inserted.iter().map(|&(_, v)| v).collect(),
            e.cdt.point_count(),
        );
        self.update_owners(mesh, &points, old_points, e.owner_changed, |v| {
            e.owners.get(v).map_or(&[][..], |o| o.as_slice())
        });

        self.splice_slots(
            &cells,
            fresh.iter().map(|f| f.slot).collect(),
            e.cdt.slot_count(),
        );
        let mut new_vertices = Vec::with_capacity(fresh.len());
        let mut new_neighbors = Vec::with_capacity(fresh.len());
        let mut new_kinds = Vec::with_capacity(fresh.len());
        for f in &fresh {
            let v = e.cdt.triangle(f.slot).unwrap_or([0; 3]);
            let nb = e.cdt.neighbors(f.slot);
            let at = |k: usize| (f.rotation + k) % 3;
            let cell_of = |u: u32| {
                if u == NO_NEIGHBOR {
                    NONE
                } else {
                    self.cell_of_slot[u as usize]
                }
            };
            let pv = |k: usize| self.point_of_vertex[v[at(k)] as usize];
            new_vertices.push([pv(0), pv(1), pv(2), NONE]);
            new_neighbors.push([
                cell_of(nb[at(0)]),
                cell_of(nb[at(1)]),
                cell_of(nb[at(2)]),
                NONE,
            ]);
            new_kinds.push(e.kind[f.slot as usize]);
        }
        let k = fresh.len();
        cells.splice(&mut mesh.cells, new_vertices, || [NONE; 4]);
        cells.splice(&mut mesh.neighbors, new_neighbors, || [NONE; 4]);
        cells.splice(&mut mesh.kind, new_kinds, || CellKind::Free);
        cells.splice(&mut cover.region_of, vec![NONE; k], || NONE);
        cells.splice(&mut cover.face_portal, vec![[NONE; 4]; k], || [NONE; 4]);
        clock.lap("numbering: splicing");
        self.link_new_cells(mesh, &cells, e.changed);
        MeshDelta {
            cells,
            removed_regions,
        }
    }

    /// The point numbers of the vertices `removed` (sorted), which no longer have one.
    pub(crate) fn forget_vertices(&mut self, removed: &[u32]) -> Vec<u32> {
        let mut points: Vec<u32> = removed
            .iter()
            .map(|&v| self.point_of_vertex[v as usize])
            .filter(|&p| p != NONE)
            .collect();
        points.sort_unstable();
        for &v in removed {
            self.point_of_vertex[v as usize] = NONE;
        }
        points
    }

    /// The cell numbers of the slots `changed` (sorted), which no longer have one.
    pub(crate) fn forget_slots(&mut self, changed: &[u32]) -> Vec<u32> {
        let mut cells = Vec::new();
        for &t in changed {
            if let Some(c) = self.cell_of_slot.get_mut(t as usize)
                && *c != NONE
            {
                cells.push(*c);
                *c = NONE;
            }
        }
        cells.sort_unstable();
        cells
    }

    /// Follows the points' renumbering: `inserted` are the new points' vertices (in order),
    /// `vertex_count` the triangulation's vertex id bound.
    pub(crate) fn splice_vertices(
        &mut self,
        points: &Renumbering,
        inserted: Vec<u32>,
        vertex_count: usize,
    ) {
        points.splice(&mut self.vertex_of_point, inserted, || NONE);
        self.point_of_vertex.resize(vertex_count, NONE);
        for i in points.first_changed()..points.end_changed() {
            self.point_of_vertex[self.vertex_of_point[i] as usize] = i as u32;
        }
    }

    /// Follows the cells' renumbering: `inserted` are the new cells' slots (in order),
    /// `slot_count` the triangulation's slot bound.
    pub(crate) fn splice_slots(
        &mut self,
        cells: &Renumbering,
        inserted: Vec<u32>,
        slot_count: usize,
    ) {
        self.cell_of_slot.resize(slot_count, NONE);
        cells.splice(&mut self.slot_of_cell, inserted, || NONE);
        for i in cells.first_changed()..cells.end_changed() {
            self.cell_of_slot[self.slot_of_cell[i] as usize] = i as u32;
        }
    }

    /// Points the kept neighbours of the new cells (`cells.inserted_at`) back at them;
    /// `changed` are the slots the edit changed (sorted).
    pub(crate) fn link_new_cells(&self, mesh: &mut CellMesh, cells: &Renumbering, changed: &[u32]) {
        let arity = mesh.arity();
        for &c in &cells.inserted_at {
            for k in 0..arity {
                let nb = mesh.neighbors[c as usize][k];
                if nb == NONE
                    || changed
                        .binary_search(&self.slot_of_cell[nb as usize])
                        .is_ok()
                {
                    continue;
                }
                let cv = mesh.cells[c as usize];
                let back = (0..arity)
                    .find(|&j| !cv[..arity].contains(&mesh.cells[nb as usize][j]))
                    .unwrap_or(0);
                mesh.neighbors[nb as usize][back] = c;
            }
        }
    }

    /// Rewrites the packed owner lists of the points whose number or owners changed
    /// (`owner_changed`: vertices; `owners_of(v)`: vertex `v`'s owners after the edit).
    pub(crate) fn update_owners<'o>(
        &self,
        mesh: &mut CellMesh,
        points: &Renumbering,
        old_points: usize,
        owner_changed: &[u32],
        owners_of: impl Fn(usize) -> &'o [ObstacleId],
    ) {
        let mut first = points.first_changed();
        let mut end = points.end_changed();
        for &v in owner_changed {
            let p = self.point_of_vertex[v as usize];
            if p != NONE {
                first = first.min(p as usize);
                end = end.max(p as usize + 1);
            }
        }
        let new_points = mesh.points.len();
        end = end.min(new_points);
        if first >= end {
            return;
        }
        let end_old = (end as i64 - (new_points as i64 - old_points as i64)) as usize;
        let a = mesh.owner_start[first] as usize;
        let b = mesh.owner_start[end_old] as usize;
        let mut ids: Vec<ObstacleId> = Vec::new();
        let mut starts = Vec::with_capacity(end - first);
        for i in first..end {
            starts.push((a + ids.len()) as u32);
            ids.extend_from_slice(owners_of(self.vertex_of_point[i] as usize));
        }
        let diff = (a + ids.len()) as i64 - b as i64;
        mesh.owner_ids.splice(a..b, ids);
        mesh.owner_start.splice(first..end_old, starts);
        if diff != 0 {
            for x in &mut mesh.owner_start[end..] {
                *x = (*x as i64 + diff) as u32;
            }
        }
    }
}

/// Renumbers the neighbour ids held by the cells (old numbering, before the splice). If the
/// cell count stays, only ids in the renumbered window change, and those are exactly the
/// entries by which the window's cells' neighbours point back at them.
pub(crate) fn renumber_neighbors(mesh: &mut CellMesh, cells: &Renumbering) {
    if !cells.keeps_length() {
        cells.apply_all(mesh.neighbors.as_flattened_mut());
        return;
    }
    let arity = mesh.arity();
    let mut fixes: Vec<(u32, usize, u32)> = Vec::new();
    for o in cells.old_changed() {
        let target = cells.apply(o as u32);
        let ov = mesh.cells[o];
        for k in 0..arity {
            let x = mesh.neighbors[o][k];
            if x == NONE {
                continue;
            }
            let xv = mesh.cells[x as usize];
            let back = (0..arity)
                .find(|&j| !ov[..arity].contains(&xv[j]))
                .unwrap_or(0);
            fixes.push((x, back, target));
        }
    }
    for (x, back, target) in fixes {
        mesh.neighbors[x as usize][back] = target;
    }
}

/// The cells around point `p`, starting from a cell `start` that has it.
pub(crate) fn cells_around(mesh: &CellMesh, start: u32, p: u32) -> Vec<u32> {
    let mut out = vec![start];
    let position = |c: u32| mesh.vertices(c).iter().position(|&v| v == p);
    let limit = mesh.cells.len();
    let mut closed = false;
    // One way round (across the edge from p to the next vertex), then the other way if the
    // fan is open (p on the hull).
    for across in [2usize, 1] {
        let mut c = start;
        for _ in 0..limit {
            let Some(i) = position(c) else { break };
            let nb = mesh.neighbors[c as usize][(i + across) % 3];
            if nb == NONE {
                break;
            }
            if nb == start {
                closed = true;
                break;
            }
            out.push(nb);
            c = nb;
        }
        if closed {
            break;
        }
    }
    out.sort_unstable();
    out.dedup();
    out
}
