//! Patching a 2D joint cover's regions, labels, portals, `S_W` and `G_A` after a local change
//! of its cell mesh, to exactly what [`crate::cover::assemble`] builds from the new mesh.
//!
//! The regions of a mesh are the components of free cells with one adjacency set, split until
//! contractible (`crate::regions`); everything about a region depends on its component alone
//! (the split compares cell numbers, which the canonical numbering keeps in order). So only the
//! components that hold a new cell, or a kept cell whose adjacency set changed or whose old
//! region lost cells, are flooded again, on a [`SubMesh`] of their cells; every other region
//! stays as it was, renumbered. Regions, portals and label indices are ordered by keys that
//! do not depend on the numbering (adjacency set and centroid; region pair and centroid), so
//! the new ones are merged into the kept ones ([`Renumbering`]) instead of sorting everything.

use std::cmp::Ordering;

use crate::canonical::{Renumbering, insertion_point};
use crate::cover::PhaseClock;
use crate::cover::{
    JointCover, Portal, PortalId, Region, RegionId, make_portal, mark_holes_of,
    measure_and_centroid, portal_order, region_order, set_range,
};
use crate::graph::Nerve;
use crate::label::RegionLabel;
use crate::mesh::NONE;
use crate::regions::{SetTable, SubMesh, flood_regions};
use crate::scene::ObstacleId;

/// What changed in the mesh, for [`reassemble`].
pub(crate) struct Change<'a> {
    /// Old cell numbers to new; `inserted_at` are the new cells.
    pub(crate) cells: &'a Renumbering,
    /// Old ids of the regions that lost cells.
    pub(crate) removed_regions: &'a [u32],
    /// Kept cells (new numbers) whose adjacency set may have changed.
    pub(crate) set_changed_cells: &'a [u32],
}

/// A region found by flooding again.
struct Fresh {
    set: Vec<ObstacleId>,
    cells: Vec<u32>,
    measure: f64,
    centroid: [f64; 3],
    contractible: bool,
    split: bool,
}

/// Patches `cover` (its mesh, with `region_of` and `face_portal` already renumbered to the new
/// cells and [`NONE`] on the new ones) after a mesh change. `nerve` is kept up to date with
/// `cover.obstacle_graph` unless `nerve_too` is false (the caller rebuilds both).
pub(crate) fn reassemble(
    cover: &mut JointCover,
    nerve: &mut Nerve,
    change: &Change<'_>,
    nerve_too: bool,
    clock: &mut PhaseClock,
) {
    let mesh = &cover.mesh;
    let n = mesh.cells.len();
    let new_cells = &change.cells.inserted_at;
    let is_new = |c: u32| new_cells.binary_search(&c).is_ok();

    // 1. Old regions touched: those that lost cells or have a cell whose set changed.
    let mut touched: Vec<u32> = change.removed_regions.to_vec();
    for &c in change.set_changed_cells {
        let r = cover.region_of[c as usize];
        if r != NONE {
            touched.push(r);
        }
    }
    touched.sort_unstable();
    touched.dedup();

    // 2. Seeds: new free cells and the kept cells of touched regions (every kept piece of a
    //    region that lost cells borders a new cell).
    let mut seeds: Vec<u32> = Vec::new();
    let mut candidates: Vec<u32> = Vec::new();
    for &c in new_cells {
        if mesh.is_free(c) {
            seeds.push(c);
        }
        for &nb in &mesh.neighbors[c as usize][..3] {
            if nb != NONE && !is_new(nb) {
                candidates.push(nb);
            }
        }
    }
    candidates.extend(change.set_changed_cells.iter().filter(|&&c| !is_new(c)));
    let mut seen = vec![false; n];
    let mut stack = Vec::new();
    for x in candidates {
        let r = cover.region_of[x as usize];
        if r == NONE || seen[x as usize] || touched.binary_search(&r).is_err() {
            continue;
        }
        seen[x as usize] = true;
        stack.push(x);
        while let Some(c) = stack.pop() {
            seeds.push(c);
            for &nb in &mesh.neighbors[c as usize][..3] {
                if nb != NONE && !seen[nb as usize] && cover.region_of[nb as usize] == r {
                    seen[nb as usize] = true;
                    stack.push(nb);
                }
            }
        }
    }

    // 3. The components (free cells, one adjacency set) holding the seeds.
    let mut in_flood = seen;
    in_flood.iter_mut().for_each(|x| *x = false);
    let mut table = SetTable::default();
    let mut flooded: Vec<(u32, u32)> = Vec::new();
    let (mut set, mut other) = (Vec::new(), Vec::new());
    for &s in &seeds {
        if in_flood[s as usize] {
            continue;
        }
        mesh.adjacency_set_into(s, &mut set);
        let id = table.intern(&set);
        in_flood[s as usize] = true;
        stack.push(s);
        while let Some(c) = stack.pop() {
            flooded.push((c, id));
            for &nb in &mesh.neighbors[c as usize][..3] {
                if nb == NONE || in_flood[nb as usize] || !mesh.is_free(nb) {
                    continue;
                }
                mesh.adjacency_set_into(nb, &mut other);
                if other == set {
                    in_flood[nb as usize] = true;
                    stack.push(nb);
                }
            }
        }
    }
    flooded.sort_unstable();

    // 4. The old regions that go: touched ones and any with a cell in the flooded components.
    let mut deleted = touched;
    for &(c, _) in &flooded {
        let r = cover.region_of[c as usize];
        if r != NONE {
            deleted.push(r);
        }
    }
    deleted.sort_unstable();
    deleted.dedup();

    clock.lap("reassembly: affected components");
    // 5. Flood them again, alone.
    let set_of: Vec<u32> = flooded.iter().map(|&(_, s)| s).collect();
    let sub = SubMesh::new(mesh, flooded.iter().map(|&(c, _)| c).collect());
    let mut fresh: Vec<Fresh> = flood_regions(&sub, &set_of)
        .into_iter()
        .map(|r| {
            let cells: Vec<u32> = r.cells.iter().map(|&i| sub.cells[i as usize]).collect();
            let (measure, centroid) = measure_and_centroid(mesh, &cells);
            Fresh {
                set: table.sets[r.set as usize].clone(),
                cells,
                measure,
                centroid,
                contractible: r.contractible,
                split: r.split,
            }
        })
        .collect();
    fresh.sort_by(|a, b| region_order((&a.set, &a.centroid), (&b.set, &b.centroid)));

    clock.lap("reassembly: flooding");
    // 6. Region renumbering: the new regions merged among the kept ones.
    let is_deleted = |r: usize| deleted.binary_search(&(r as u32)).is_ok();
    let regions_renumbered = {
        let old = &cover.regions;
        let before: Vec<u32> = fresh
            .iter()
            .map(|f| {
                insertion_point(
                    old.len(),
                    |i| !is_deleted(i),
                    |i| {
                        region_order(
                            (&old[i].label.obstacles, &old[i].centroid),
                            (&f.set, &f.centroid),
                        ) == Ordering::Less
                    },
                ) as u32
            })
            .collect();
        Renumbering::new(old.len(), &deleted, &before)
    };
    let rr = &regions_renumbered;

    // Portals that go (those of deleted regions); kept regions that lose some.
    let mut dead_portals: Vec<u32> = Vec::new();
    for &r in &deleted {
        dead_portals.extend(cover.regions[r as usize].portals.iter().map(|p| p.0));
    }
    dead_portals.sort_unstable();
    dead_portals.dedup();
    let mut lists_changed: Vec<u32> = Vec::new();
    for &p in &dead_portals {
        for r in cover.portals[p as usize].regions {
            if !is_deleted(r.0 as usize) {
                lists_changed.push(rr.apply(r.0));
            }
        }
    }
    let mut dirty_sets: Vec<Vec<ObstacleId>> = deleted
        .iter()
        .map(|&r| cover.regions[r as usize].label.obstacles.clone())
        .collect();
    if nerve_too {
        for s in &dirty_sets {
            nerve.remove(s);
        }
        for f in &fresh {
            nerve.add(&f.set);
        }
    }
    dirty_sets.extend(fresh.iter().map(|f| f.set.clone()));

    // Kept portals: their face cells and regions renumbered (only those that can have moved:
    // with a face cell or a region in the renumbered windows).
    let cr = change.cells;
    let mut moved: Vec<u32> = Vec::new();
    for c in cr.first_changed()..cr.end_changed() {
        moved.extend(cover.face_portal[c].iter().copied().filter(|&p| p != NONE));
    }
    moved.sort_unstable();
    moved.dedup();
    for &p in &moved {
        if dead_portals.binary_search(&p).is_ok() {
            continue;
        }
        let f = &mut cover.portals[p as usize].faces[0];
        f.0 = cr.apply(f.0);
    }
    // Regions in the renumbered window moved: so did their portals' region ids.
    let mut relabelled: Vec<u32> = Vec::new();
    for r in rr.old_changed() {
        if !is_deleted(r) {
            relabelled.extend(cover.regions[r].portals.iter().map(|p| p.0));
        }
    }
    relabelled.sort_unstable();
    relabelled.dedup();
    for &p in &relabelled {
        if dead_portals.binary_search(&p).is_ok() {
            continue;
        }
        let q = &mut cover.portals[p as usize];
        q.regions = q.regions.map(|r| RegionId(rr.apply(r.0)));
    }

    clock.lap("reassembly: region merge");
    // 7. Splice the regions in; number the cells of the new ones.
    let new_regions: Vec<Region> = fresh
        .iter()
        .map(|f| Region {
            id: RegionId(0),
            label: RegionLabel {
                obstacles: f.set.clone(),
                index: 0,
            },
            measure: f.measure,
            centroid: f.centroid,
            cells: f.cells.len(),
            contractible: f.contractible,
            split: f.split,
            absorbed: 0,
            hole: None,
            portals: Vec::new(),
        })
        .collect();
    rr.splice(&mut cover.regions, new_regions, || Region {
        id: RegionId(NONE),
        label: RegionLabel {
            obstacles: Vec::new(),
            index: 0,
        },
        measure: 0.0,
        centroid: [0.0; 3],
        cells: 0,
        contractible: false,
        split: false,
        absorbed: 0,
        hole: None,
        portals: Vec::new(),
    });
    for i in rr.first_changed()..rr.end_changed().min(cover.regions.len()) {
        cover.regions[i].id = RegionId(i as u32);
    }
    rr.apply_all(&mut cover.region_of);
    for (j, f) in fresh.iter().enumerate() {
        for &c in &f.cells {
            cover.region_of[c as usize] = rr.inserted_at[j];
        }
    }

    clock.lap("reassembly: region splice");
    // 8. New portals: the faces of flooded cells between different regions.
    let mesh = &cover.mesh;
    let region_of = &cover.region_of;
    let mut fresh_portals: Vec<Portal> = Vec::new();
    for &(c, _) in &flooded {
        let rc = region_of[c as usize];
        for k in 0..3 {
            let nb = mesh.neighbors[c as usize][k];
            if nb == NONE {
                continue;
            }
            let rn = region_of[nb as usize];
            if rn == NONE || rn == rc {
                continue;
            }
            // Each face once: from the smaller region's side when both cells were flooded.
            if rc < rn {
                fresh_portals.push(make_portal(mesh, [rc, rn], vec![(c, k as u8)]));
            } else if !in_flood[nb as usize] {
                let back = mesh.back_index(nb, c) as u8;
                fresh_portals.push(make_portal(mesh, [rn, rc], vec![(nb, back)]));
            }
        }
    }
    fresh_portals.sort_by(portal_order);

    clock.lap("reassembly: new portals");
    // 9. Portal renumbering.
    let portals_renumbered = {
        let old = &cover.portals;
        let is_dead = |p: usize| dead_portals.binary_search(&(p as u32)).is_ok();
        let before: Vec<u32> = fresh_portals
            .iter()
            .map(|q| {
                insertion_point(
                    old.len(),
                    |i| !is_dead(i),
                    |i| portal_order(&old[i], q) == Ordering::Less,
                ) as u32
            })
            .collect();
        Renumbering::new(old.len(), &dead_portals, &before)
    };
    let pr = &portals_renumbered;

    // Portal lists of kept regions: renumbered where portals moved, without dead ones.
    let mut remap_lists: Vec<u32> = lists_changed;
    for p in pr.old_changed() {
        if dead_portals.binary_search(&(p as u32)).is_err() {
            remap_lists.extend(cover.portals[p].regions.iter().map(|r| r.0));
        }
    }
    remap_lists.sort_unstable();
    remap_lists.dedup();
    let is_fresh_region = |r: u32| rr.inserted_at.binary_search(&r).is_ok();
    let mut emptied: Vec<u32> = Vec::new();
    for &r in &remap_lists {
        if is_fresh_region(r) {
            continue;
        }
        let list = &mut cover.regions[r as usize].portals;
        let was_empty = list.is_empty();
        for p in list.iter_mut() {
            p.0 = pr.apply(p.0);
        }
        list.retain(|p| p.0 != NONE);
        if was_empty != list.is_empty() {
            emptied.push(r);
        }
    }

    // Faces that lose their portal: those of dead portals (in new cell numbers).
    let cleared: Vec<(u32, usize)> = dead_portals
        .iter()
        .map(|&p| cover.portals[p as usize].faces[0])
        .map(|(c, k)| (cr.apply(c), k as usize))
        .filter(|&(c, _)| c != NONE)
        .collect();

    clock.lap("reassembly: portal merge");
    // Splice the portals in.
    let new_edges: Vec<[RegionId; 2]> = fresh_portals.iter().map(|p| p.regions).collect();
    pr.splice(&mut cover.portals, fresh_portals, || Portal {
        id: PortalId(NONE),
        regions: [RegionId(NONE); 2],
        faces: Vec::new(),
        width: 0.0,
        centroid: [0.0; 3],
    });
    pr.splice(&mut cover.complex.edges, new_edges, || [RegionId(NONE); 2]);
    let portal_count = cover.portals.len();
    let window = pr.first_changed()..pr.end_changed().min(portal_count);
    for i in window.clone() {
        cover.portals[i].id = PortalId(i as u32);
    }

    // The portal of every face: cleared where portals went or cells are new, then written
    // for the portals whose ids are new.
    let mesh = &cover.mesh;
    let face_portal = &mut cover.face_portal;
    let mut set_both =
        |c: u32, k: usize, value: u32| mesh.set_on_both_sides(face_portal, c, k, value);
    for &(c, k) in &cleared {
        set_both(c, k, NONE);
    }
    for &c in new_cells {
        for k in 0..3 {
            set_both(c, k, NONE);
        }
    }
    for i in window {
        let (c, k) = cover.portals[i].faces[0];
        set_both(c, k as usize, i as u32);
    }
    for &p in &relabelled {
        let q = pr.apply(p);
        if q != NONE {
            cover.complex.edges[q as usize] = cover.portals[q as usize].regions;
        }
    }
    for i in pr.first_changed()..pr.end_changed().min(portal_count) {
        cover.complex.edges[i] = cover.portals[i].regions;
    }
    let mut pushed: Vec<u32> = Vec::new();
    for &q in &pr.inserted_at {
        let [a, b] = cover.portals[q as usize].regions;
        pushed.extend([a.0, b.0]);
        cover.regions[a.0 as usize].portals.push(PortalId(q));
        cover.regions[b.0 as usize].portals.push(PortalId(q));
    }
    pushed.sort_unstable();
    pushed.dedup();
    for &r in &pushed {
        cover.regions[r as usize].portals.sort_unstable();
    }

    clock.lap("reassembly: portal splice");
    // 10. Label indices and hole numbers of the sets that changed.
    dirty_sets.sort();
    dirty_sets.dedup();
    let mut hole_obstacles: Vec<ObstacleId> = dirty_sets
        .iter()
        .filter(|s| s.len() == 1)
        .map(|s| s[0])
        .collect();
    for &r in emptied.iter().chain(&pushed) {
        let s = &cover.regions[r as usize].label.obstacles;
        if s.len() == 1 {
            hole_obstacles.push(s[0]);
        }
    }
    for s in &dirty_sets {
        let range = set_range(&cover.regions, s);
        for (k, i) in range.enumerate() {
            cover.regions[i].label.index = k as u32;
        }
    }
    hole_obstacles.sort_unstable();
    hole_obstacles.dedup();
    for o in hole_obstacles {
        mark_holes_of(&mut cover.regions, o);
    }

    // 11. S_W (its edges are up to date) and G_A's simplices.
    cover.complex.region_count = cover.regions.len();
    if nerve_too {
        nerve.update(&mut cover.obstacle_graph);
    }
    clock.lap("reassembly: labels, holes, G_A");
}
