//! What the assembly of a 3D cover keeps for the next one after an edit of its cell mesh, so
//! that only what the edit can have changed is computed again, with a result equal to
//! assembling the edited mesh from nothing.
//!
//! * Flooding ([`FloodMemo`]): components with no changed cell in or next to them, and their
//!   regions, are taken over.
//! * Portals: the faces between two regions whose cells (and adjacency sets, which order
//!   them) did not change are the same faces;
//!   their portals (the components of those faces joined across free edges) are the same
//!   unless a face has a *dirty* point — a vertex of a new cell or of a kept cell whose
//!   adjacency set or mark changed — since only cells around a face's edges decide whether
//!   the edges are free. Portals of changed regions, and pairs with a dirty face, are found
//!   again from their faces.
//! * `S_W`'s 2-cells: the loop around an edge depends on the cells around it, their regions
//!   and portals. An edge with no dirty end and no face of a newly found portal has the same
//!   cells around it, all in unchanged regions (entering a changed region would cross a face
//!   of a newly found portal, which holds the edge), so its loop is the old one with the
//!   portals renumbered; the edges of newly found portals' faces are walked again.
//!
//! Kept regions and portals keep their relative order (their ordering keys do not change), so
//! renumbering them is monotone and canonical forms stay canonical.

use crate::canonical::Renumbering;
use crate::cover::{
    JointCover, Portal, PortalId, Region, RegionId, face_components, make_portal, portal_order,
};
use crate::graph::{Crossing, edge_cycles};
use crate::mesh::{CellMesh, NONE};
use crate::regions::FloodMemo;
use crate::scene::ObstacleId;

/// What the last assembly of a cover leaves for the next one (see the module documentation).
#[derive(Debug, Clone, Default)]
pub(crate) struct AssemblyMemo {
    /// The flood's components and the cells' adjacency sets.
    pub(crate) flood: FloodMemo,
    /// Whether the fields below describe an earlier assembly (followed through edits).
    ready: bool,
    /// The old region of each cell ([`NONE`]: obstacle cell or new cell).
    region_of: Vec<u32>,
    /// The old regions' cell counts and adjacency sets.
    region_cells: Vec<usize>,
    region_sets: Vec<Vec<ObstacleId>>,
    /// The old portals (faces renumbered; faces of removed cells are [`NONE`]).
    portals: Vec<Portal>,
    /// The old portal of each face (renumbered; [`NONE`] on new cells).
    face_portal: Vec<[u32; 4]>,
    /// The old 2-cells by edge (points renumbered).
    edge_cycles: Vec<([u32; 2], Vec<Crossing>)>,
    /// Points on a changed cell since the last assembly.
    dirty_point: Vec<bool>,
    /// The new and changed cells since the last assembly (their vertices are the dirty
    /// points).
    dirty_cells: Vec<u32>,
    /// The new cells since the last assembly.
    new_cells: Vec<u32>,
}

/// The portals of an assembly, and each old portal's new id ([`NONE`]: found again).
pub(crate) struct RememberedPortals {
    pub(crate) portals: Vec<Portal>,
    pub(crate) face_portal: Vec<[u32; 4]>,
    old_to_new: Vec<u32>,
    /// The portals found again (new ids).
    fresh: Vec<u32>,
}

impl AssemblyMemo {
    /// Follows an edit of `mesh` (already edited) from the cover `old` assembled before it
    /// (whose regions and portals it takes): `cells` and `points` renumber the old cells and
    /// points, and `changed` are the kept cells (new numbers) that may have changed their
    /// adjacency set or kind.
    pub(crate) fn renumber(
        &mut self,
        mesh: &CellMesh,
        cells: &Renumbering,
        points: &Renumbering,
        changed: &[u32],
        old: &mut JointCover,
    ) {
        self.flood.renumber(mesh, cells, changed);
        if !self.ready {
            return;
        }
        self.region_of = std::mem::take(&mut old.region_of);
        self.region_cells = old.regions.iter().map(|r| r.cells).collect();
        self.region_sets = old
            .regions
            .iter_mut()
            .map(|r| std::mem::take(&mut r.label.obstacles))
            .collect();
        self.portals = std::mem::take(&mut old.portals);
        self.face_portal = std::mem::take(&mut old.face_portal);
        points.splice(
            &mut self.dirty_point,
            vec![true; points.inserted_at.len()],
            || true,
        );
        for &c in cells.inserted_at.iter().chain(changed) {
            for &p in &mesh.cells[c as usize] {
                self.dirty_point[p as usize] = true;
            }
        }
        let follow = |list: &mut Vec<u32>| {
            list.retain_mut(|c| {
                *c = cells.apply(*c);
                *c != NONE
            })
        };
        follow(&mut self.dirty_cells);
        follow(&mut self.new_cells);
        self.dirty_cells
            .extend(cells.inserted_at.iter().chain(changed).copied());
        self.new_cells.extend(cells.inserted_at.iter().copied());
        cells.splice(
            &mut self.region_of,
            vec![NONE; cells.inserted_at.len()],
            || NONE,
        );
        cells.splice(
            &mut self.face_portal,
            vec![[NONE; 4]; cells.inserted_at.len()],
            || [NONE; 4],
        );
        for p in &mut self.portals {
            for f in &mut p.faces {
                f.0 = cells.apply(f.0);
            }
        }
        let dirty = &self.dirty_point;
        self.edge_cycles.retain_mut(|(edge, _)| {
            *edge = edge.map(|p| points.apply(p));
            edge.iter().all(|&p| p != NONE && !dirty[p as usize])
        });
    }

    /// The portals of a mesh whose regions are `regions`, with `region_of` its cells'.
    pub(crate) fn portals(
        &mut self,
        mesh: &CellMesh,
        region_of: &[u32],
        regions: &[Region],
    ) -> Option<RememberedPortals> {
        let region_count = regions.len();
        if !self.ready || self.region_of.len() != mesh.cells.len() {
            return None;
        }
        // New regions whose cells and set are exactly an old region's (so their order among
        // themselves is kept): new -> old, and back.
        const MIXED: u32 = NONE - 1;
        let mut old_of = vec![NONE; region_count];
        let mut count = vec![0usize; region_count];
        let mut first_cell = vec![NONE; region_count];
        for (c, &r) in region_of.iter().enumerate() {
            if r == NONE {
                continue;
            }
            let o = self.region_of[c];
            let slot = &mut old_of[r as usize];
            if count[r as usize] == 0 {
                *slot = o;
                first_cell[r as usize] = c as u32;
            } else if *slot != o {
                *slot = MIXED;
            }
            count[r as usize] += 1;
        }
        let mut new_of = vec![NONE; self.region_cells.len()];
        for (r, o) in old_of.iter_mut().enumerate() {
            if *o == NONE
                || *o == MIXED
                || self.region_cells.get(*o as usize) != Some(&count[r])
                || self.region_sets.get(*o as usize) != Some(&regions[r].label.obstacles)
            {
                *o = NONE;
            } else {
                new_of[*o as usize] = r as u32;
            }
        }
        let unchanged = |r: u32| old_of[r as usize] != NONE;
        let dirty_portal = self.portals_at_dirty_points(mesh);

        // Old portals between unchanged regions: kept, unless a face of their pair is dirty.
        let mut faces: Vec<((u32, u32), (u32, u8))> = Vec::new();
        let old_portals = std::mem::take(&mut self.portals);
        let old_count = old_portals.len();
        // Each old portal's new regions, if it is kept.
        let mut keep: Vec<Option<[u32; 2]>> = vec![None; old_count];
        let mut start = 0;
        for group in old_portals.chunk_by(|a, b| a.regions == b.regions) {
            let end = start + group.len();
            let [a, b] = group[0].regions.map(|r| new_of[r.0 as usize]);
            if a != NONE && b != NONE {
                if dirty_portal[start..end].iter().any(|&d| d) {
                    for p in group {
                        faces.extend(p.faces.iter().map(|&f| ((a, b), f)));
                    }
                } else {
                    keep[start..end].fill(Some([a, b]));
                }
            }
            start = end;
        }
        let mut kept: Vec<(Portal, u32)> = Vec::new();
        let mut dropped_faces: Vec<(u32, u8)> = Vec::new();
        for (i, (mut p, k)) in old_portals.into_iter().zip(keep).enumerate() {
            if let Some([a, b]) = k {
                p.regions = [RegionId(a), RegionId(b)];
                kept.push((p, i as u32));
            } else {
                dropped_faces.extend(p.faces);
            }
        }
        // Faces of changed regions' cells, each once (from the smaller region's side when
        // both regions changed).
        let changed_cells = cells_of_changed(mesh, region_of, &first_cell, &count, &unchanged);
        for c in changed_cells {
            let c = c as usize;
            let rc = region_of[c];
            for (k, &nb) in mesh.neighbors[c].iter().enumerate() {
                if nb == NONE {
                    continue;
                }
                let rn = region_of[nb as usize];
                if rn == NONE || rn == rc {
                    continue;
                }
                if rc < rn {
                    faces.push(((rc, rn), (c as u32, k as u8)));
                } else if unchanged(rn) {
                    let back = mesh.back_index(nb, c as u32) as u8;
                    faces.push(((rn, rc), (nb, back)));
                }
            }
        }
        faces.sort_unstable();
        let mut portals: Vec<(Portal, u32)> = kept;
        for group in faces.chunk_by(|x, y| x.0 == y.0) {
            let (a, b) = group[0].0;
            let list: Vec<(u32, u8)> = group.iter().map(|x| x.1).collect();
            for component in face_components(mesh, &list) {
                portals.push((make_portal(mesh, [a, b], component), NONE));
            }
        }
        portals.sort_by(|x, y| portal_order(&x.0, &y.0));
        let mut old_to_new = vec![NONE; old_count];
        let mut fresh = Vec::new();
        let mut out = Vec::with_capacity(portals.len());
        for (i, (mut p, old)) in portals.into_iter().enumerate() {
            p.id = PortalId(i as u32);
            if old == NONE {
                fresh.push(i as u32);
            } else {
                old_to_new[old as usize] = i as u32;
            }
            out.push(p);
        }
        // The old faces' portals renumbered (gone where their portal was not kept), then the
        // faces of the portals found again.
        // (Every old entry is on a face of its portal, or on a kept cell's face toward a new
        // cell when the portal's face was listed from a cell that went.)
        let mut face_portal = std::mem::take(&mut self.face_portal);
        for &x in &self.new_cells {
            for k in 0..4 {
                mesh.set_on_both_sides(&mut face_portal, x, k, NONE);
            }
        }
        let mut set_both = |(c, k): (u32, u8), portal: u32| {
            if c != NONE {
                mesh.set_on_both_sides(&mut face_portal, c, k as usize, portal);
            }
        };
        for &f in &dropped_faces {
            set_both(f, NONE);
        }
        for (i, &now) in old_to_new.iter().enumerate() {
            if now != NONE && now != i as u32 {
                for &f in &out[now as usize].faces {
                    set_both(f, now);
                }
            }
        }
        for &i in &fresh {
            for &f in &out[i as usize].faces {
                set_both(f, i);
            }
        }
        Some(RememberedPortals {
            portals: out,
            face_portal,
            old_to_new,
            fresh,
        })
    }

    /// Which old portals (by id) have a face with a dirty point: found from the stars of the
    /// dirty points (the cells around a point are face-connected through faces holding it),
    /// reading the old portal ids still in `face_portal`.
    fn portals_at_dirty_points(&self, mesh: &CellMesh) -> Vec<bool> {
        let mut dirty = vec![false; self.portals.len()];
        let mut done = vec![false; mesh.points.len()];
        let mut star: Vec<u32> = Vec::new();
        for &x in &self.dirty_cells {
            for &p in &mesh.cells[x as usize] {
                if std::mem::replace(&mut done[p as usize], true) {
                    continue;
                }
                star.clear();
                star.push(x);
                let mut next = 0;
                while next < star.len() {
                    let y = star[next];
                    next += 1;
                    for (k, &v) in mesh.cells[y as usize].iter().enumerate() {
                        if v == p {
                            continue;
                        }
                        let portal = self.face_portal[y as usize][k];
                        if portal != NONE {
                            dirty[portal as usize] = true;
                        }
                        let nb = mesh.neighbors[y as usize][k];
                        if nb != NONE && !star.contains(&nb) {
                            star.push(nb);
                        }
                    }
                }
            }
        }
        dirty
    }

    /// `S_W`'s 2-cells, by edge, for portals found by [`AssemblyMemo::portals`].
    pub(crate) fn edge_cycles(
        &self,
        mesh: &CellMesh,
        region_of: &[u32],
        found: &RememberedPortals,
    ) -> Vec<([u32; 2], Vec<Crossing>)> {
        let portals = &found.portals;
        let faces = found
            .fresh
            .iter()
            .flat_map(|&p| portals[p as usize].faces.iter().copied());
        let mut walked = edge_cycles(mesh, region_of, &found.face_portal, portals, faces);
        let mut again: Vec<[u32; 2]> = found
            .fresh
            .iter()
            .flat_map(|&p| portals[p as usize].faces.iter())
            .flat_map(|&(c, k)| {
                let (f, _) = mesh.face_array(c, k as usize);
                [(0, 1), (1, 2), (0, 2)].map(|(i, j)| [f[i].min(f[j]), f[i].max(f[j])])
            })
            .collect();
        again.sort_unstable();
        again.dedup();
        for (edge, cycle) in &self.edge_cycles {
            if again.binary_search(edge).is_ok() {
                continue;
            }
            let renumbered: Option<Vec<Crossing>> = cycle
                .iter()
                .map(|x| {
                    let p = found.old_to_new[x.portal.0 as usize];
                    (p != NONE).then_some(Crossing {
                        portal: PortalId(p),
                        forward: x.forward,
                    })
                })
                .collect();
            if let Some(cycle) = renumbered {
                walked.push((*edge, cycle));
            }
        }
        walked
    }

    /// Remembers an assembly of `mesh`: its 2-cells (its regions and portals are taken from
    /// the cover by the next [`AssemblyMemo::renumber`]).
    pub(crate) fn remember(
        &mut self,
        edge_cycles: Vec<([u32; 2], Vec<Crossing>)>,
        mesh: &CellMesh,
    ) {
        self.flood.summarize(mesh);
        let point_count = mesh.points.len();
        self.ready = true;
        self.region_of = Vec::new();
        self.region_cells = Vec::new();
        self.region_sets = Vec::new();
        self.portals = Vec::new();
        self.face_portal = Vec::new();
        self.edge_cycles = edge_cycles;
        self.dirty_point = vec![false; point_count];
        self.dirty_cells = Vec::new();
        self.new_cells = Vec::new();
    }
}

/// The cells of the regions `unchanged` refuses, found by flooding each from its first cell
/// across faces within it (`count` its cells); all free cells in a changed region, by a scan,
/// if a region is not face-connected.
fn cells_of_changed(
    mesh: &CellMesh,
    region_of: &[u32],
    first_cell: &[u32],
    count: &[usize],
    unchanged: &impl Fn(u32) -> bool,
) -> Vec<u32> {
    let mut out: Vec<u32> = Vec::new();
    let mut seen: std::collections::HashSet<u32> = std::collections::HashSet::new();
    for (r, &start) in first_cell.iter().enumerate() {
        if start == NONE || unchanged(r as u32) {
            continue;
        }
        let from = out.len();
        seen.insert(start);
        out.push(start);
        let mut next = from;
        while next < out.len() {
            let c = out[next];
            next += 1;
            for &nb in &mesh.neighbors[c as usize] {
                if nb != NONE && region_of[nb as usize] == r as u32 && seen.insert(nb) {
                    out.push(nb);
                }
            }
        }
        if out.len() - from != count[r] {
            return (0..region_of.len() as u32)
                .filter(|&c| region_of[c as usize] != NONE && !unchanged(region_of[c as usize]))
                .collect();
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three cells in a row (0–1 and 1–2 share faces) with regions given per cell.
    fn row(region_of: &[u32]) -> (CellMesh, Vec<u32>, Vec<usize>) {
        let mut mesh = CellMesh::empty(3);
        mesh.cells = vec![[0, 1, 2, 3], [1, 2, 3, 4], [2, 3, 4, 5]];
        mesh.neighbors = vec![
            [1, NONE, NONE, NONE],
            [2, NONE, NONE, 0],
            [NONE, NONE, NONE, 1],
        ];
        let regions = 1 + *region_of.iter().max().unwrap_or(&0) as usize;
        let mut first = vec![NONE; regions];
        let mut count = vec![0; regions];
        for (c, &r) in region_of.iter().enumerate() {
            if first[r as usize] == NONE {
                first[r as usize] = c as u32;
            }
            count[r as usize] += 1;
        }
        (mesh, first, count)
    }

    #[test]
    fn the_cells_of_changed_regions_are_found_connected_or_not() {
        // Face-connected regions: region 0 is cells 0 and 1, found by flooding.
        let region_of = [0, 0, 1];
        let (mesh, first, count) = row(&region_of);
        let mut cells = cells_of_changed(&mesh, &region_of, &first, &count, &|r| r == 1);
        cells.sort_unstable();
        assert_eq!(cells, vec![0, 1]);
        // Region 0 in two pieces (cells 0 and 2): the scan finds both.
        let region_of = [0, 1, 0];
        let (mesh, first, count) = row(&region_of);
        let mut cells = cells_of_changed(&mesh, &region_of, &first, &count, &|r| r == 1);
        cells.sort_unstable();
        assert_eq!(cells, vec![0, 2]);
    }
}
