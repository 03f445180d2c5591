//! Updating a 3D joint cover after obstacles move, appear or disappear, without sampling,
//! tetrahedralizing and refining the whole scene again.
//!
//! A 3D cover's point set is the samples `P_0` and the conforming refinement's points: round
//! `r` adds every new point the tetrahedra of `DT(P_r)` ask for (`crate::build3`), so each
//! `P_{r+1}` is a function of `P_r`, and the tetrahedralization of the final set is unique
//! (ties are broken by a perturbation that depends on coordinates only). An edit changes `P_0`
//! only on the edited obstacles' surfaces. Round by round, a tetrahedron whose circumscribed
//! ball misses the *zone* — the edited obstacles' boxes and every point whose membership
//! changed so far — is a tetrahedron of both the old and the new `DT(P_r)`, new in the same
//! round in both, and asks for the same point: its recorded fix is kept. The tetrahedra whose
//! balls meet the zone are found in a Delaunay tetrahedralization of the points near it (at
//! first those the old tetrahedralization's tetrahedra there need), widened until the balls of
//! those tetrahedra and of their neighbours hold no point left out of it (then the local ones
//! are exactly the global ones), and asked again. The new final point set is
//! then exactly a rebuild's; the kept tetrahedralization loses the points that went and gains
//! the new ones (removed all at once), the cover's mesh follows in the canonical numbering by a
//! merge (`crate::numbering3`), and the assembly takes over the components, regions, portals
//! and 2-cells the edit cannot have changed (`crate::assembly_memo`), so the result equals a
//! rebuild's cover.

use std::collections::{BTreeMap, HashMap, HashSet};

use smallvec::SmallVec;

use finer_triangulate::{DelaunayMesh3, Insertion3, Location3, NO_NEIGHBOR};

use crate::assembly_memo::AssemblyMemo;
use crate::build3::{
    Ball, Fix, MAX_ROUNDS, assemble_spatial, cell_kind, coordinate_order, fixes_of, refine_spatial,
    round_points,
};
use crate::cover::{JointCover, PhaseClock};
use crate::incremental::UpdateError;
use crate::mesh::{CellKind, CellMesh};
use crate::numbering::Numbering;
use crate::numbering3::SpatialEdit;
use crate::sample3::{
    complete_owners, key, owner_tolerance, owners_of, sample_mesh, touching_crossings,
};
use crate::scene::{Geometry, Mesh, ObstacleId, Scene, Spatial};
use crate::{CoverError, DecomposeOptions};

/// What the last 3D update did, for benchmarks and tests.
#[derive(Debug, Clone, PartialEq)]
pub struct UpdateStats3 {
    /// Obstacles (ids after the edit) whose surface was sampled again.
    pub changed: Vec<ObstacleId>,
    /// Obstacles of the old scene that went away or moved (ids before the edit).
    pub changed_before: Vec<ObstacleId>,
    /// Points removed from and inserted into the tetrahedralization.
    pub points_removed: usize,
    /// Points inserted.
    pub points_inserted: usize,
    /// Refinement rounds replayed.
    pub rounds: usize,
    /// Points in the local tetrahedralizations, summed over rounds and attempts.
    pub local_points: usize,
    /// Times the local tetrahedralization's reach was widened (it was not closed).
    pub reach_widenings: usize,
    /// Balls of local tetrahedra that reach beyond the local points' box and were found empty
    /// of the points outside it.
    pub balls_beyond_reach: usize,
    /// Whether the update fell back to a full rebuild (after a failed local step).
    pub rebuilt: bool,
    /// Seconds spent in each step, in order.
    pub phases: Vec<(&'static str, f64)>,
    /// Seconds of the refinement replay's local work, summed over rounds: gathering the points
    /// near the zone, tetrahedralizing them, checking the tetrahedralization is closed, asking
    /// the tetrahedra for fixes.
    pub replay: [(&'static str, f64); 4],
}

impl Default for UpdateStats3 {
    fn default() -> Self {
        UpdateStats3 {
            changed: Vec::new(),
            changed_before: Vec::new(),
            points_removed: 0,
            points_inserted: 0,
            rounds: 0,
            local_points: 0,
            reach_widenings: 0,
            balls_beyond_reach: 0,
            rebuilt: false,
            phases: Vec::new(),
            replay: [
                ("gather", 0.0),
                ("tetrahedralize", 0.0),
                ("closure", 0.0),
                ("fixes", 0.0),
            ],
        }
    }
}

/// A live point of the tetrahedralization and what made it.
#[derive(Debug, Clone, PartialEq)]
struct PointInfo {
    p: [f64; 3],
    /// Its vertex id in the tetrahedralization (unused in a new point's record).
    vertex: u32,
    /// 0 for a sample, `r + 1` for a point round `r` of refinement added.
    round: u32,
    /// The obstacle a refinement point lies on.
    on: Option<ObstacleId>,
    /// The samplers that produced a sample (an obstacle or wall, `None` for the box's unowned
    /// clip points).
    origins: SmallVec<[Option<ObstacleId>; 2]>,
    /// The pairs of touching obstacles whose feature edges cross at a sample.
    crossings: SmallVec<[[ObstacleId; 2]; 1]>,
}

/// A 3D joint cover that follows edits of its scene (see the module documentation).
#[derive(Debug, Clone)]
pub struct IncrementalCover3 {
    scene: Scene,
    h: f64,
    mesh: DelaunayMesh3,
    /// Owners of each vertex id (stale for removed vertices).
    owners: Vec<Vec<ObstacleId>>,
    /// Feature edges of each obstacle mesh (index = id - 1).
    features: Vec<Vec<[[f64; 3]; 2]>>,
    /// The refinement's fixes by round.
    fixes: Vec<Vec<Fix>>,
    rounds: usize,
    /// Live points by position.
    points: HashMap<[u64; 3], PointInfo>,
    /// `points` in a grid.
    grid: PointGrid,
    cover: JointCover,
    /// The cover's points and cells as `mesh`'s vertices and tetrahedra.
    numbering: Numbering,
    /// The cover's flood (components and their regions).
    memo: AssemblyMemo,
    last: UpdateStats3,
    /// Set when an update failed part way: the kept state no longer matches `cover`, so the
    /// next update rebuilds.
    stale: bool,
}

/// An axis-aligned box, grown point by point.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Zone {
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Zone {
    fn empty() -> Self {
        Zone {
            lo: [f64::INFINITY; 3],
            hi: [f64::NEG_INFINITY; 3],
        }
    }
    fn is_empty(&self) -> bool {
        (0..3).any(|k| self.lo[k] > self.hi[k])
    }
    fn add(&mut self, p: &[f64; 3]) {
        for k in 0..3 {
            self.lo[k] = self.lo[k].min(p[k]);
            self.hi[k] = self.hi[k].max(p[k]);
        }
    }
    fn contains(&self, p: &[f64; 3]) -> bool {
        (0..3).all(|k| p[k] >= self.lo[k] && p[k] <= self.hi[k])
    }
    fn grown(&self, by: f64) -> Zone {
        Zone {
            lo: self.lo.map(|x| x - by),
            hi: self.hi.map(|x| x + by),
        }
    }
    fn meets(&self, ball: &Ball) -> bool {
        !self.is_empty() && ball.meets(&self.lo, &self.hi)
    }
}

impl IncrementalCover3 {
    /// Decomposes a 3D scene, keeping what later updates need. The resolution stays fixed for
    /// the life of the cover (the default is taken from the scene as given).
    ///
    /// # Errors
    /// The scene is 2D, the resolution is bad, or the triangulation fails.
    pub fn new(scene: &Scene, options: &DecomposeOptions) -> Result<Self, UpdateError> {
        let started = std::time::Instant::now();
        let Geometry::Spatial(spatial) = &scene.geometry else {
            return Err(UpdateError::NotSpatial);
        };
        let h = crate::resolution(scene, options)?;
        let built = refine_spatial(scene, spatial, h, started, true)?;
        let mut points = HashMap::with_capacity(built.mesh.points().len());
        for (v, p) in built.mesh.points().iter().enumerate() {
            if built.mesh.representative(v as u32) != v as u32 {
                continue;
            }
            let (round, on) = built
                .refinement
                .round_of
                .get(v)
                .copied()
                .unwrap_or((0, None));
            points.insert(
                key(p),
                PointInfo {
                    p: *p,
                    vertex: v as u32,
                    round,
                    on,
                    origins: SmallVec::new(),
                    crossings: SmallVec::new(),
                },
            );
        }
        for (x, pair) in &built.crossing_origins {
            if let Some(info) = points.get_mut(&key(x))
                && !info.crossings.contains(pair)
            {
                info.crossings.push(*pair);
            }
        }
        for (x, o) in &built.sample_origins {
            if let Some(info) = points.get_mut(&key(x))
                && !info.origins.contains(o)
            {
                info.origins.push(*o);
            }
        }
        Ok(IncrementalCover3 {
            scene: scene.clone(),
            h,
            mesh: built.mesh,
            owners: built.owners,
            features: built.features,
            fixes: built.refinement.fixes,
            rounds: built.refinement.rounds,
            grid: PointGrid::new(&points, spatial.bounds.min, spatial.bounds.max),
            points,
            cover: built.cover,
            numbering: built.numbering.unwrap_or_default(),
            memo: built.memo,
            last: UpdateStats3::default(),
            stale: false,
        })
    }

    /// The current cover (equal to decomposing the current scene at the same resolution).
    pub fn cover(&self) -> &JointCover {
        &self.cover
    }

    /// The current scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The resolution the cover was built with.
    pub fn resolution(&self) -> f64 {
        self.h
    }

    /// What the last update did.
    pub fn last_update(&self) -> &UpdateStats3 {
        &self.last
    }

    /// Updates the cover to `edited`: the same room (bounds, walls mode and walls) with
    /// obstacles moved, added or removed. Obstacles are matched by name; one whose name is new
    /// is added, one whose name is gone is removed, one whose mesh differs has changed.
    ///
    /// # Errors
    /// `edited` is 2D or a different room (the cover is then unchanged), or the cover cannot
    /// be built (for instance [`CoverError::RefinementIncomplete`]); the cover then stays as it
    /// was (only its walk index is dropped, and [`last_update`](Self::last_update) still
    /// describes the last update that succeeded), and the next update rebuilds.
    pub fn update(&mut self, edited: &Scene) -> Result<(), UpdateError> {
        let Geometry::Spatial(new_spatial) = &edited.geometry else {
            return Err(UpdateError::NotSpatial);
        };
        let Geometry::Spatial(old_spatial) = &self.scene.geometry else {
            return Err(UpdateError::NotSpatial);
        };
        same_room(old_spatial, new_spatial, &self.scene, edited)?;
        self.cover.forget_walks();
        if self.stale {
            return self.rebuild(edited);
        }
        match self.update_locally(edited, new_spatial) {
            Ok(()) => Ok(()),
            // A local step the tetrahedralization refused, or a replay that ran out of rounds
            // (a rebuild then fails the same way): rebuild, for the rebuild's answer.
            Err(UpdateError::Cover(
                CoverError::Triangulation(_) | CoverError::RefinementIncomplete { .. },
            )) => self.rebuild(edited),
            Err(e) => {
                self.stale = true;
                Err(e)
            }
        }
    }

    /// Replaces everything by a rebuild of `edited`; on failure the cover stays as it was and
    /// the next update rebuilds too.
    fn rebuild(&mut self, edited: &Scene) -> Result<(), UpdateError> {
        let options = DecomposeOptions {
            resolution: Some(self.h),
        };
        match IncrementalCover3::new(edited, &options) {
            Ok(fresh) => {
                *self = fresh;
                self.last.rebuilt = true;
                Ok(())
            }
            Err(e) => {
                self.stale = true;
                Err(e)
            }
        }
    }

    fn update_locally(&mut self, edited: &Scene, new_spatial: &Spatial) -> Result<(), UpdateError> {
        let started = std::time::Instant::now();
        let mut clock = PhaseClock::start();
        let Geometry::Spatial(old_spatial) = &self.scene.geometry else {
            return Err(UpdateError::NotSpatial);
        };
        let h = self.h;
        let tol = owner_tolerance(new_spatial);
        // 1. Which obstacles changed, and the old ids' new ids.
        let old_by_name = by_name(old_spatial);
        let changed_before = differing(old_spatial, new_spatial);
        let changed = differing(new_spatial, old_spatial);
        let old_count = old_spatial.obstacle_count();
        let id_map: Vec<Option<ObstacleId>> = (0..=old_count as u32)
            .map(|i| {
                let name = old_spatial.name(ObstacleId(i))?;
                edited.id_of(name)
            })
            .collect();
        let remap = |o: ObstacleId| id_map.get(o.0 as usize).copied().flatten();
        // The zone: the changed obstacles' boxes, before and after.
        let mut zone = Zone::empty();
        for &o in &changed_before {
            for v in old_spatial.mesh(o).map_or(&[][..], |m| &m.vertices[..]) {
                zone.add(v);
            }
        }
        for &o in &changed {
            for v in new_spatial.mesh(o).map_or(&[][..], |m| &m.vertices[..]) {
                zone.add(v);
            }
        }
        let owner_zone = zone.grown(4.0 * tol);
        zone = clamp(owner_zone, new_spatial);
        clock.lap("scene diff");

        // 2. The new samples: the changed obstacles' old samples go, their new ones come.
        //    `next` holds every point whose record differs from the old one (`None`: gone).
        let mut next: HashMap<[u64; 3], Option<PointInfo>> = HashMap::new();
        // (The changed obstacles' old samples lie on them, inside the zone's grid buckets.)
        let mut touched: Vec<[u64; 3]> = self
            .grid
            .within(&owner_zone, |_| true)
            .into_iter()
            .filter_map(|k| Some((k, self.points.get(k)?)))
            .filter(|(_, info)| {
                info.origins
                    .iter()
                    .any(|o| o.is_some_and(|o| changed_before.contains(&o)))
                    || info
                        .crossings
                        .iter()
                        .any(|pair| pair.iter().any(|o| changed_before.contains(o)))
            })
            .map(|(k, _)| *k)
            .collect();
        touched.sort_unstable();
        for k in touched {
            let Some(info) = self.points.get(&k) else {
                continue;
            };
            let mut info = info.clone();
            info.origins
                .retain(|o| !o.is_some_and(|o| changed_before.contains(&o)));
            info.crossings
                .retain(|pair| !pair.iter().any(|o| changed_before.contains(o)));
            if info.origins.is_empty() && info.crossings.is_empty() && info.round == 0 {
                next.insert(k, None);
            } else {
                next.insert(k, Some(info));
            }
        }
        // Old ids to new ids in everything kept (nothing to do when no id moved: a move).
        let renumbered = id_map
            .iter()
            .enumerate()
            .skip(1)
            .any(|(i, o)| *o != Some(ObstacleId(i as u32)));
        if renumbered {
            renumber(&mut self.points, &mut self.owners, &remap, &mut next);
        }
        let mut fixes = std::mem::take(&mut self.fixes);
        for round in &mut fixes {
            for f in round.iter_mut() {
                match remap(f.on) {
                    Some(n) => f.on = n,
                    // On a removed obstacle: its ball meets the zone, so it is asked again.
                    None => f.ball.radius = f64::INFINITY,
                }
            }
        }
        let mut features: Vec<Vec<[[f64; 3]; 2]>> = Vec::with_capacity(new_spatial.meshes.len());
        for m in &new_spatial.meshes {
            let old = old_by_name.get(m.name.as_str()).copied();
            let keep = old.is_some_and(|i| same_mesh(&old_spatial.meshes[i], m));
            match old {
                Some(i) if keep => features.push(self.features.get(i).cloned().unwrap_or_default()),
                _ => {
                    let f = sample_mesh(m, h, |x| {
                        let info = sample_record(&mut next, &self.points, x);
                        if !info.origins.contains(&Some(m.id)) {
                            info.origins.push(Some(m.id));
                        }
                    });
                    features.push(f);
                }
            }
        }
        // Crossings of the changed obstacles' feature edges with those of obstacles they touch.
        let wanted = |[a, c]: [ObstacleId; 2]| changed.contains(&a) || changed.contains(&c);
        touching_crossings(new_spatial, &features, wanted, |x, pair| {
            let info = sample_record(&mut next, &self.points, x);
            if !info.crossings.contains(&pair) {
                info.crossings.push(pair);
            }
        });
        // Drop records equal to the old ones.
        next.retain(|k, v| self.points.get(k) != v.as_ref());
        clock.lap("sampling");

        // 3. Refinement replayed round by round.
        let mut stats = UpdateStats3 {
            changed: changed.clone(),
            changed_before: changed_before.clone(),
            ..UpdateStats3::default()
        };
        let mut new_fixes: Vec<Vec<Fix>> = Vec::new();
        let mut rounds = 0;
        // The first reach: what the old tetrahedralization needs around the zone.
        let mut local = Local::new(4.0 * h, &zone, reach_needed(&self.mesh, &zone));
        let mut finished = false;
        // (Round MAX_ROUNDS only asks: a rebuild that ran out of rounds is finished if its
        // last round's tetrahedra ask for nothing new.)
        for round in 0..=MAX_ROUNDS {
            for info in next.values().flatten() {
                zone.add(&info.p);
            }
            for k in next.keys() {
                if let Some(info) = self.points.get(k) {
                    zone.add(&info.p);
                }
            }
            zone = clamp(zone, new_spatial);
            let old = fixes.get(round).map_or(&[][..], |f| &f[..]);
            let (mut kept, dropped): (Vec<Fix>, Vec<Fix>) =
                old.iter().partition(|f| !zone.meets(&f.ball));
            if !zone.is_empty() {
                let asked = self.local_fixes(
                    &mut local,
                    round as u32,
                    &zone,
                    new_spatial,
                    &features,
                    &next,
                    &owner_zone,
                    &mut stats,
                )?;
                kept.extend(asked);
            }
            let wanted = round_points(&kept);
            let mut added = Vec::new();
            for (p, on) in &wanted {
                let k = key(p);
                let now = match next.get(&k) {
                    Some(v) => v.as_ref().map(|i| i.round),
                    None => self.points.get(&k).map(|i| i.round),
                };
                if now.is_some_and(|r| r <= round as u32) {
                    continue;
                }
                added.push(k);
                let info = PointInfo {
                    p: *p,
                    vertex: self.points.get(&k).map_or(u32::MAX, |i| i.vertex),
                    round: round as u32 + 1,
                    on: Some(*on),
                    origins: SmallVec::new(),
                    crossings: SmallVec::new(),
                };
                if self.points.get(&k) == Some(&info) {
                    next.remove(&k);
                } else {
                    next.insert(k, Some(info));
                }
            }
            // Old points of this round that no fix asks for any more.
            added.sort_unstable();
            for f in &dropped {
                let k = key(&f.point);
                if added.binary_search(&k).is_ok() || next.contains_key(&k) {
                    continue;
                }
                if self
                    .points
                    .get(&k)
                    .is_some_and(|i| i.round == round as u32 + 1)
                {
                    next.insert(k, None);
                }
            }
            // Finished as the rebuild is: no new point, and no fix at all (fixes asking only for
            // existing points are a stall there).
            if round == MAX_ROUNDS {
                finished = kept.is_empty();
                break;
            }
            if added.is_empty() {
                finished = kept.is_empty();
                new_fixes.push(kept);
                break;
            }
            new_fixes.push(kept);
            rounds = round + 1;
        }
        if !finished {
            // The rebuild runs out of rounds or stalls too: the update rebuilds for its error.
            return Err(CoverError::RefinementIncomplete {
                rounds,
                resolution: h,
            }
            .into());
        }
        // Old refinement points of rounds the new refinement did not reach (none if it went
        // as far: no point's round is above its refinement's rounds).
        let mut late: Vec<[u64; 3]> = if self.rounds > rounds {
            self.points
                .iter()
                .filter(|(k, i)| i.round as usize > rounds && !next.contains_key(*k))
                .map(|(k, _)| *k)
                .collect()
        } else {
            Vec::new()
        };
        late.sort_unstable();
        for k in late {
            next.insert(k, None);
        }
        stats.rounds = new_fixes.len();
        clock.lap("conforming refinement");

        // 4. The tetrahedralization: points that went, then points that came.
        let mut changes: Vec<([u64; 3], Option<PointInfo>)> = next.into_iter().collect();
        changes.sort_by_key(|(k, _)| *k);
        self.mesh.record_edits();
        let mut removed_vertices = Vec::new();
        let mut inserted_vertices = Vec::new();
        for (k, info) in &changes {
            if info.is_none()
                && let Some(old) = self.points.remove(k)
            {
                removed_vertices.push(old.vertex);
                stats.points_removed += 1;
            }
        }
        // At once (the samples of one surface share most of their stars); one by one if the
        // batch is refused (several hull vertices over a flat hole).
        if self.mesh.remove_all(&removed_vertices).is_err() {
            for &v in &removed_vertices {
                self.mesh.remove(v).map_err(CoverError::from)?;
            }
        }
        let changed_keys: Vec<[u64; 3]> = changes.iter().map(|(k, _)| *k).collect();
        for (k, info) in changes {
            let Some(mut info) = info else { continue };
            match self.points.get(&k) {
                Some(old) => info.vertex = old.vertex,
                None => {
                    match self.mesh.insert(info.p).map_err(CoverError::from)? {
                        Insertion3::Vertex(v) => {
                            info.vertex = v;
                            inserted_vertices.push(v);
                        }
                        Insertion3::Duplicate(v) => info.vertex = v,
                    }
                    stats.points_inserted += 1;
                }
            }
            self.points.insert(k, info);
        }
        // Owners near the changed obstacles and of every changed point, again.
        self.owners.resize(self.mesh.points().len(), Vec::new());
        // (The old points near the change through the grid; every new point is a change.)
        let mut near_keys: Vec<[u64; 3]> = self
            .grid
            .within(&owner_zone, |_| true)
            .into_iter()
            .copied()
            .chain(changed_keys.iter().copied())
            .collect();
        for k in &changed_keys {
            self.grid.set(k, self.points.get(k));
        }
        near_keys.sort_unstable();
        near_keys.dedup();
        let mut near: Vec<&PointInfo> = near_keys
            .iter()
            .filter_map(|k| self.points.get(k))
            .collect();
        near.sort_by(|a, b| coordinate_order(&a.p, &b.p));
        let mut owner_changed = Vec::with_capacity(near.len());
        for info in near {
            self.owners[info.vertex as usize] = owners_now(new_spatial, info, tol);
            owner_changed.push(info.vertex);
        }
        if renumbered {
            // Every owner list was renumbered.
            owner_changed = self.numbering.vertex_of_point.clone();
        }
        let edits = self.mesh.take_edits();
        clock.lap("tetrahedralization edit");

        // 5. The cell mesh in canonical numbering: the new cells spliced in, the kept cells
        //    whose mark can have changed (those that can hold a point inside a changed
        //    obstacle, before or after) marked again.
        let mut cell_mesh = std::mem::replace(&mut self.cover.mesh, CellMesh::empty(3));
        let (cells, points) = self.numbering.update_spatial(
            &mut cell_mesh,
            &SpatialEdit {
                mesh: &self.mesh,
                owners: &self.owners,
                changed: &edits,
                removed_vertices: &removed_vertices,
                inserted_vertices: &inserted_vertices,
                owner_changed: &owner_changed,
            },
            |corners| cell_kind(new_spatial, corners),
        );
        clock.lap("canonical numbering");
        // The kept cells that can meet the changed obstacles (all of them after additions and
        // removals, which renumber obstacle ids).
        // (A point whose owners were found again off the zone, a changed record far away,
        // makes it all of them too.)
        let off_zone = owner_changed
            .iter()
            .any(|&v| !owner_zone.contains(&self.mesh.points()[v as usize]));
        let near = if renumbered || off_zone {
            None
        } else {
            cells_meeting(&cell_mesh, &cells.inserted_at, &owner_zone)
        };
        let near = near.unwrap_or_else(|| (0..cell_mesh.cells.len() as u32).collect());
        let remarked = mark_again(
            &mut cell_mesh,
            &cells.inserted_at,
            &near,
            &owner_zone,
            new_spatial,
            |o| {
                if renumbered { remap(o) } else { Some(o) }
            },
        );
        clock.lap("obstacle cells");
        // Kept cells whose adjacency set or kind may have changed: those with a vertex whose
        // owners were found again (all near the change, or all after a renumbering), and those
        // whose mark changed.
        let mut owners_changed = vec![false; cell_mesh.points.len()];
        for &v in &owner_changed {
            let p = self.numbering.point_of_vertex[v as usize];
            if p != crate::mesh::NONE {
                owners_changed[p as usize] = true;
            }
        }
        let changed_cells: Vec<u32> = near
            .iter()
            .copied()
            .filter(|&c| {
                cells.inserted_at.binary_search(&c).is_err()
                    && (remarked.binary_search(&c).is_ok()
                        || cell_mesh.cells[c as usize]
                            .iter()
                            .any(|&p| owners_changed[p as usize]))
            })
            .collect();
        self.memo
            .renumber(&cell_mesh, &cells, &points, &changed_cells, &mut self.cover);
        clock.lap("assembly memo");
        self.fixes = new_fixes;
        self.features = features;
        self.rounds = rounds;
        self.scene = edited.clone();
        drop(local);
        clock.lap("scene copy");
        let Geometry::Spatial(spatial) = &self.scene.geometry else {
            return Err(UpdateError::NotSpatial);
        };
        let before = clock.phases.clone();
        let cover = assemble_spatial(
            &self.scene,
            spatial,
            h,
            cell_mesh,
            rounds,
            PhaseClock::start(),
            started,
            Some(&mut self.memo),
        );
        let mut after = PhaseClock::start();
        drop(std::mem::replace(&mut self.cover, cover));
        after.lap("old cover dropped");
        stats.phases = before;
        stats.phases.extend(self.cover.stats.phases.iter().cloned());
        stats.phases.extend(after.phases);
        self.last = stats;
        Ok(())
    }

    /// The points of the new `P_round` (rounds up to `round`) inside `reach`, in coordinate
    /// order; `exactly` keeps only those of round `round`.
    fn gather<'a>(
        &'a self,
        next: &'a HashMap<[u64; 3], Option<PointInfo>>,
        reach: &Zone,
        round: u32,
        exactly: bool,
    ) -> Vec<&'a PointInfo> {
        let old: Vec<&[u64; 3]> = if exactly {
            self.grid.within(reach, |r| r == round)
        } else {
            self.grid.within(reach, |r| r <= round)
        };
        let mut out: Vec<&PointInfo> = old
            .into_iter()
            .filter(|k| !next.contains_key(*k))
            .filter_map(|k| self.points.get(k))
            .filter(|i| reach.contains(&i.p))
            .chain(
                next.values()
                    .flatten()
                    .filter(|i| reach.contains(&i.p))
                    .filter(|i| i.round == round || (!exactly && i.round < round)),
            )
            .collect();
        out.sort_by(|a, b| coordinate_order(&a.p, &b.p));
        out
    }

    /// The points [`gather`](Self::gather) gives that the local tetrahedralization lacks, in
    /// Hilbert order (each insertion's walk starts next to the one before).
    fn missing<'a>(
        &'a self,
        local: &Local,
        next: &'a HashMap<[u64; 3], Option<PointInfo>>,
        reach: &Zone,
        round: u32,
        exactly: bool,
    ) -> Vec<&'a PointInfo> {
        let lacking = self
            .gather(next, reach, round, exactly)
            .into_iter()
            .filter(|i| !local.present.contains(&key(&i.p)))
            .collect();
        hilbert_sorted(lacking)
    }

    /// The owners of a point of the local tetrahedralization.
    fn owners_for(
        &self,
        info: &PointInfo,
        spatial: &Spatial,
        owner_zone: &Zone,
        tol: f64,
    ) -> Vec<ObstacleId> {
        if owner_zone.contains(&info.p) || info.vertex == u32::MAX {
            owners_now(spatial, info, tol)
        } else {
            self.owners
                .get(info.vertex as usize)
                .cloned()
                .unwrap_or_default()
        }
    }

    /// The fixes the tetrahedra of the new `DT(P_round)` whose balls meet `zone` ask for (only
    /// those new in this round), from `local`: the tetrahedralization of the points around
    /// the zone, given this round's points, and rebuilt with a wider reach until it holds
    /// all of those tetrahedra and their neighbours.
    #[allow(clippy::too_many_arguments)]
    fn local_fixes(
        &self,
        local: &mut Local,
        round: u32,
        zone: &Zone,
        spatial: &Spatial,
        features: &[Vec<[[f64; 3]; 2]>],
        next: &HashMap<[u64; 3], Option<PointInfo>>,
        owner_zone: &Zone,
        stats: &mut UpdateStats3,
    ) -> Result<Vec<Fix>, UpdateError> {
        let tol = owner_tolerance(spatial);
        let bounds = &spatial.bounds;
        let mut lap = {
            let mut t = std::time::Instant::now();
            move |slot: &mut (&'static str, f64)| {
                slot.1 += t.elapsed().as_secs_f64();
                t = std::time::Instant::now();
            }
        };
        // This round's new points, into the kept tetrahedralization.
        if local.mesh.is_some() && round > 0 {
            let fresh = self.missing(local, next, &local.reach, round, true);
            stats.local_points += fresh.len();
            lap(&mut stats.replay[0]);
            for info in fresh {
                local.insert(info, self.owners_for(info, spatial, owner_zone, tol))?;
            }
            lap(&mut stats.replay[1]);
        }
        loop {
            let reach = clamp(local.around(zone), spatial);
            let whole =
                (0..3).all(|k| reach.lo[k] <= bounds.min[k] && reach.hi[k] >= bounds.max[k]);
            let covered = local.mesh.is_some()
                && (0..3)
                    .all(|k| local.reach.lo[k] <= reach.lo[k] && local.reach.hi[k] >= reach.hi[k]);
            if !covered && local.mesh.is_some() {
                // Wider: the points between the old reach and the new one, in Hilbert order.
                let wider = Zone {
                    lo: std::array::from_fn(|k| reach.lo[k].min(local.reach.lo[k])),
                    hi: std::array::from_fn(|k| reach.hi[k].max(local.reach.hi[k])),
                };
                let shell = self.missing(local, next, &wider, round, false);
                stats.local_points += shell.len();
                lap(&mut stats.replay[0]);
                for info in shell {
                    local.insert(info, self.owners_for(info, spatial, owner_zone, tol))?;
                }
                local.reach = wider;
                lap(&mut stats.replay[1]);
            } else if !covered {
                // The first build.
                let all = self.gather(next, &reach, round, false);
                stats.local_points += all.len();
                let pts: Vec<[f64; 3]> = all.iter().map(|i| i.p).collect();
                lap(&mut stats.replay[0]);
                match DelaunayMesh3::new(&pts) {
                    Ok(m) => {
                        local.mesh = Some(m);
                        local.balls.clear();
                        local.checked = None;
                        local.reach = reach;
                        local.round_of = all.iter().map(|i| i.round).collect();
                        local.present = all.iter().map(|i| key(&i.p)).collect();
                        local.owners = all
                            .iter()
                            .map(|i| self.owners_for(i, spatial, owner_zone, tol))
                            .collect();
                    }
                    Err(e) if whole => return Err(CoverError::from(e).into()),
                    Err(_) => {
                        lap(&mut stats.replay[1]);
                        local.grow();
                        stats.reach_widenings += 1;
                        continue;
                    }
                }
                lap(&mut stats.replay[1]);
            } else if local.checked == Some(*zone) {
                // Nothing new since the last check of this zone: the tetrahedra whose balls
                // meet it are the same, and none has a vertex of this round.
                return Ok(Vec::new());
            }
            let Some(mesh) = local.mesh.as_ref() else {
                local.grow();
                stats.reach_widenings += 1;
                continue;
            };
            let reach = local.reach;
            let whole =
                (0..3).all(|k| reach.lo[k] <= bounds.min[k] && reach.hi[k] >= bounds.max[k]);
            let pts = mesh.points();
            // Sides of the reach on the room's boundary hold no points beyond them.
            let check_lo: [f64; 3] = std::array::from_fn(|k| {
                if reach.lo[k] <= bounds.min[k] {
                    f64::NEG_INFINITY
                } else {
                    reach.lo[k]
                }
            });
            let check_hi: [f64; 3] = std::array::from_fn(|k| {
                if reach.hi[k] >= bounds.max[k] {
                    f64::INFINITY
                } else {
                    reach.hi[k]
                }
            });
            let mut balls = std::mem::take(&mut local.balls);
            balls.resize(mesh.id_bound() as usize, None);
            let mut ball_of = |t: u32, v: &[u32; 4]| match balls[t as usize] {
                Some((w, ball)) if w == *v => ball,
                _ => {
                    let ball = Ball::around(&v.map(|i| pts[i as usize]));
                    balls[t as usize] = Some((*v, ball));
                    ball
                }
            };
            let on_room_boundary = |f: [[f64; 3]; 3]| {
                (0..3).any(|k| {
                    f.iter().all(|p| p[k] == bounds.min[k])
                        || f.iter().all(|p| p[k] == bounds.max[k])
                })
            };
            // A local tetrahedron is one of the new `DT(P_round)` if its ball (rounding
            // included) holds no point of `P_round` beyond the reach: all points in it are
            // local then.
            let mut beyond = 0;
            let mut global = |ball: &Ball| {
                if ball.inside(&check_lo, &check_hi) {
                    true
                } else if self.grid.misses(ball, &reach, round) {
                    beyond += 1;
                    true
                } else {
                    false
                }
            };
            let mut closed = true;
            let mut affected: Vec<[u32; 4]> = Vec::new();
            if !whole {
                for (t, f) in mesh.hull_facets() {
                    let Some(v) = mesh.tetrahedron(t) else {
                        continue;
                    };
                    let face = facet(&v, f as usize).map(|i| pts[i as usize]);
                    if !on_room_boundary(face)
                        && beyond_meets(&face, &pts[v[f as usize] as usize], zone)
                    {
                        closed = false;
                        break;
                    }
                }
            }
            if closed {
                for (t, v) in mesh.tetrahedra() {
                    let ball = ball_of(t, &v);
                    if !zone.meets(&ball) {
                        continue;
                    }
                    if !whole {
                        if !global(&ball) {
                            closed = false;
                            break;
                        }
                        let neighbours = mesh.neighbors(t).unwrap_or([NO_NEIGHBOR; 4]);
                        for (k, &n) in neighbours.iter().enumerate() {
                            let ok = if n == NO_NEIGHBOR {
                                on_room_boundary(facet(&v, k).map(|i| pts[i as usize]))
                            } else {
                                mesh.tetrahedron(n).is_some_and(|w| global(&ball_of(n, &w)))
                            };
                            if !ok {
                                closed = false;
                                break;
                            }
                        }
                        if !closed {
                            break;
                        }
                    }
                    if round == 0 || v.iter().any(|&i| local.round_of[i as usize] == round) {
                        affected.push(v);
                    }
                }
            }
            local.balls = balls;
            stats.balls_beyond_reach += beyond;
            lap(&mut stats.replay[2]);
            if !closed {
                local.grow();
                stats.reach_widenings += 1;
                continue;
            }
            local.checked = Some(*zone);
            let fixes = fixes_of(spatial, features, pts, &local.owners, &affected);
            lap(&mut stats.replay[3]);
            return Ok(fixes);
        }
    }
}

/// The Delaunay tetrahedralization of the new `P_r` within a box around the zone, kept from
/// round to round (`P_{r+1}` only adds points to `P_r`).
struct Local {
    mesh: Option<DelaunayMesh3>,
    /// The box its points were gathered from.
    reach: Zone,
    /// How far the reach extends beyond the zone, below and above on each axis.
    below: [f64; 3],
    above: [f64; 3],
    /// Round and owners of each local vertex.
    round_of: Vec<u32>,
    owners: Vec<Vec<ObstacleId>>,
    /// Keys of the local vertices.
    present: HashSet<[u64; 3]>,
    /// The zone the last closure check passed for, while no point came since.
    checked: Option<Zone>,
    /// The circumscribed ball of each local tetrahedron id, with the vertices it was
    /// computed for (checked on use: ids are reused as the mesh changes).
    balls: Vec<Option<([u32; 4], Ball)>>,
}

/// The live points in buckets of a uniform grid over the room, for gathering those in a box;
/// kept up to date through updates.
#[derive(Debug, Clone)]
struct PointGrid {
    lo: [f64; 3],
    cell: f64,
    dims: [usize; 3],
    /// Each bucket's points.
    buckets: Vec<Vec<GridEntry>>,
}

/// A point in a [`PointGrid`] bucket: position, round and key.
type GridEntry = ([f64; 3], u32, [u64; 3]);

impl PointGrid {
    fn new(points: &HashMap<[u64; 3], PointInfo>, lo: [f64; 3], hi: [f64; 3]) -> Self {
        let extent: [f64; 3] = std::array::from_fn(|k| (hi[k] - lo[k]).max(f64::MIN_POSITIVE));
        // About eight points a bucket.
        let volume: f64 = extent.iter().product();
        let cell = (8.0 * volume / points.len().max(1) as f64)
            .cbrt()
            .max(extent.iter().fold(0.0f64, |a, &b| a.max(b)) / 256.0);
        let dims: [usize; 3] = std::array::from_fn(|k| ((extent[k] / cell).ceil() as usize).max(1));
        let mut grid = PointGrid {
            lo,
            cell,
            dims,
            buckets: vec![Vec::new(); dims[0] * dims[1] * dims[2]],
        };
        for (k, info) in points {
            let b = grid.bucket(&info.p);
            grid.buckets[b].push((info.p, info.round, *k));
        }
        grid
    }

    /// Records point `key`'s new record (`None`: gone).
    fn set(&mut self, key: &[u64; 3], info: Option<&PointInfo>) {
        let p = key.map(f64::from_bits);
        let b = self.bucket(&p);
        let bucket = &mut self.buckets[b];
        bucket.retain(|e| e.2 != *key);
        if let Some(info) = info {
            bucket.push((info.p, info.round, *key));
        }
    }

    fn index(&self, p: &[f64; 3]) -> [usize; 3] {
        std::array::from_fn(|k| {
            let x = ((p[k] - self.lo[k]) / self.cell).floor();
            if x.is_nan() || x < 0.0 {
                0
            } else {
                (x as usize).min(self.dims[k] - 1)
            }
        })
    }

    fn bucket(&self, p: &[f64; 3]) -> usize {
        let [i, j, k] = self.index(p);
        (i * self.dims[1] + j) * self.dims[2] + k
    }

    /// Whether no point of rounds up to `round` outside `reach` lies in `ball` (its sphere
    /// included).
    fn misses(&self, ball: &Ball, reach: &Zone, round: u32) -> bool {
        if !ball.radius.is_finite() {
            return false;
        }
        let r2 = ball.radius * ball.radius;
        let lo = ball.center.map(|x| x - ball.radius);
        let hi = ball.center.map(|x| x + ball.radius);
        let (a, b) = (self.index(&lo), self.index(&hi));
        for i in a[0]..=b[0] {
            for j in a[1]..=b[1] {
                for k in a[2]..=b[2] {
                    // The bucket's box, padded against rounding in `index`.
                    let corner = [i, j, k];
                    let pad = 1e-6 * self.cell;
                    let blo: [f64; 3] =
                        std::array::from_fn(|d| self.lo[d] + corner[d] as f64 * self.cell - pad);
                    let bhi: [f64; 3] = std::array::from_fn(|d| blo[d] + self.cell + 2.0 * pad);
                    // (Boundary buckets hold the points beyond the grid too.)
                    let edge = (0..3).any(|d| corner[d] == 0 || corner[d] + 1 == self.dims[d]);
                    if !edge
                        && ((0..3).all(|d| blo[d] >= reach.lo[d] && bhi[d] <= reach.hi[d])
                            || !ball.meets(&blo, &bhi))
                    {
                        continue;
                    }
                    let bucket = &self.buckets[(i * self.dims[1] + j) * self.dims[2] + k];
                    for (p, r, _) in bucket {
                        if *r <= round
                            && !reach.contains(p)
                            && (0..3).map(|d| (p[d] - ball.center[d]).powi(2)).sum::<f64>() <= r2
                        {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    /// Keys of the points inside `zone` whose round `rounds` accepts.
    fn within(&self, zone: &Zone, rounds: impl Fn(u32) -> bool) -> Vec<&[u64; 3]> {
        let (a, b) = (self.index(&zone.lo), self.index(&zone.hi));
        let mut out = Vec::new();
        for i in a[0]..=b[0] {
            for j in a[1]..=b[1] {
                let first = (i * self.dims[1] + j) * self.dims[2];
                for bucket in &self.buckets[first + a[2]..=first + b[2]] {
                    for (p, r, k) in bucket {
                        if rounds(*r) && zone.contains(p) {
                            out.push(k);
                        }
                    }
                }
            }
        }
        out
    }
}

impl Local {
    /// Starts with a reach of at least `margin` beyond `zone`, holding `wanted`.
    fn new(margin: f64, zone: &Zone, wanted: Zone) -> Self {
        let beyond = |d: f64| if d.is_finite() { d.max(margin) } else { margin };
        Local {
            mesh: None,
            reach: Zone::empty(),
            below: std::array::from_fn(|k| beyond(zone.lo[k] - wanted.lo[k])),
            above: std::array::from_fn(|k| beyond(wanted.hi[k] - zone.hi[k])),
            round_of: Vec::new(),
            owners: Vec::new(),
            present: HashSet::new(),
            checked: None,
            balls: Vec::new(),
        }
    }

    /// The reach around `zone` (before clamping to the room).
    fn around(&self, zone: &Zone) -> Zone {
        Zone {
            lo: std::array::from_fn(|k| zone.lo[k] - self.below[k]),
            hi: std::array::from_fn(|k| zone.hi[k] + self.above[k]),
        }
    }

    /// Widens the reach on every side.
    fn grow(&mut self) {
        for d in self.below.iter_mut().chain(self.above.iter_mut()) {
            *d *= GROWTH;
        }
    }

    fn insert(&mut self, info: &PointInfo, owners: Vec<ObstacleId>) -> Result<(), UpdateError> {
        let Some(mesh) = self.mesh.as_mut() else {
            return Ok(());
        };
        if let Insertion3::Vertex(v) = mesh.insert(info.p).map_err(CoverError::from)? {
            debug_assert_eq!(v as usize, self.round_of.len());
            self.round_of.push(info.round);
            self.owners.push(owners);
            self.present.insert(key(&info.p));
            self.checked = None;
        }
        Ok(())
    }
}

/// The owners a point has in `spatial`: a sample's samplers and every boundary through it; a
/// refinement point's obstacle and every boundary through it.
fn owners_now(spatial: &Spatial, info: &PointInfo, tol: f64) -> Vec<ObstacleId> {
    match info.on {
        Some(on) if info.round > 0 => owners_of(spatial, &info.p, on),
        _ => {
            let mut list: Vec<ObstacleId> = info.origins.iter().flatten().copied().collect();
            for o in info.crossings.iter().flatten() {
                if !list.contains(o) {
                    list.push(*o);
                }
            }
            complete_owners(spatial, &info.p, &mut list, tol);
            list
        }
    }
}

/// Puts the obstacle ids held by `points`, `next` and the vertex `owners`
/// through `remap` (old ids to new, `None` for an obstacle that went).
fn renumber(
    points: &mut HashMap<[u64; 3], PointInfo>,
    owners: &mut [Vec<ObstacleId>],
    remap: &impl Fn(ObstacleId) -> Option<ObstacleId>,
    next: &mut HashMap<[u64; 3], Option<PointInfo>>,
) {
    for info in points.values_mut().chain(next.values_mut().flatten()) {
        info.origins = info
            .origins
            .iter()
            .filter_map(|o| match o {
                None => Some(None),
                Some(o) => remap(*o).map(Some),
            })
            .collect();
        info.on = info.on.and_then(remap);
        info.crossings = remap_pairs(&info.crossings, remap);
    }
    for list in owners {
        list.retain_mut(|o| match remap(*o) {
            Some(n) => {
                *o = n;
                true
            }
            None => false,
        });
        // (Owner lists are sorted; an edit may list the obstacles in another order.)
        list.sort_unstable();
    }
}

/// The cells of `mesh` whose box meets `zone`, ascending (a superset of the cells that meet
/// the zone, which are face-connected), found by flooding across faces, through cells whose
/// box meets it, from the cells of `seeds` that surely meet the zone: those with a vertex
/// inside it or holding its centre. `None` if no seed surely meets it.
fn cells_meeting(mesh: &CellMesh, seeds: &[u32], zone: &Zone) -> Option<Vec<u32>> {
    let meets = |c: u32| box_meets(mesh, c, zone);
    let centre: [f64; 3] = std::array::from_fn(|k| 0.5 * (zone.lo[k] + zone.hi[k]));
    let surely = |c: u32| {
        let corners = mesh.cells[c as usize].map(|v| mesh.points[v as usize]);
        corners.iter().any(|p| zone.contains(p)) || holds(&corners, &centre)
    };
    let mut seen = vec![false; mesh.cells.len()];
    let mut stack: Vec<u32> = seeds.iter().copied().filter(|&c| surely(c)).collect();
    if stack.is_empty() {
        return None;
    }
    for &c in &stack {
        seen[c as usize] = true;
    }
    let mut out = Vec::new();
    while let Some(c) = stack.pop() {
        out.push(c);
        for &nb in &mesh.neighbors[c as usize] {
            if nb != crate::mesh::NONE && !seen[nb as usize] && meets(nb) {
                seen[nb as usize] = true;
                stack.push(nb);
            }
        }
    }
    out.sort_unstable();
    Some(out)
}

/// Whether the box of cell `c` meets `zone`.
fn box_meets(mesh: &CellMesh, c: u32, zone: &Zone) -> bool {
    let corners = mesh.cells[c as usize].map(|v| mesh.points[v as usize]);
    (0..3).all(|k| {
        let lo = corners.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
        let hi = corners
            .iter()
            .map(|p| p[k])
            .fold(f64::NEG_INFINITY, f64::max);
        lo <= zone.hi[k] && hi >= zone.lo[k]
    })
}

/// Marks again the kept cells among `candidates` (ascending; new cells, in `new_cells`, are
/// skipped) whose box meets `zone`, and gives their obstacle marks their new ids (`new_id`;
/// every cell must be a candidate when ids change). Returns the kept cells whose mark changed
/// from free to obstacle or back, ascending.
fn mark_again(
    mesh: &mut CellMesh,
    new_cells: &[u32],
    candidates: &[u32],
    zone: &Zone,
    spatial: &Spatial,
    new_id: impl Fn(ObstacleId) -> Option<ObstacleId> + Sync,
) -> Vec<u32> {
    use rayon::prelude::*;
    let marks: Vec<(u32, CellKind)> = candidates
        .par_iter()
        .filter(|&&c| new_cells.binary_search(&c).is_err())
        .map(|&c| {
            let kind = mesh.kind[c as usize];
            let now = if box_meets(mesh, c, zone) {
                let corners = mesh.cells[c as usize].map(|v| mesh.points[v as usize]);
                cell_kind(spatial, &corners)
            } else if let CellKind::Obstacle(o) = kind {
                new_id(o).map_or(CellKind::Free, CellKind::Obstacle)
            } else {
                kind
            };
            (c, now)
        })
        .collect();
    let mut flipped = Vec::new();
    for (c, now) in marks {
        let kind = &mut mesh.kind[c as usize];
        if (*kind == CellKind::Free) != (now == CellKind::Free) {
            flipped.push(c);
        }
        *kind = now;
    }
    flipped
}

/// Whether tetrahedron `t` holds `p` (its boundary included).
fn holds(t: &[[f64; 3]; 4], p: &[f64; 3]) -> bool {
    use finer_triangulate::predicates::orient3d;
    let [a, b, c, d] = t;
    let sign = orient3d(a, b, c, d).signum();
    [
        orient3d(p, b, c, d),
        orient3d(a, p, c, d),
        orient3d(a, b, p, d),
        orient3d(a, b, c, p),
    ]
    .iter()
    .all(|&x| x * sign >= 0.0)
}

/// Whether two obstacle meshes are the same.
fn same_mesh(a: &Mesh, b: &Mesh) -> bool {
    a.vertices == b.vertices && a.triangles == b.triangles && a.shape == b.shape
}

/// The mesh index of each obstacle name.
fn by_name(spatial: &Spatial) -> BTreeMap<&str, usize> {
    spatial
        .meshes
        .iter()
        .enumerate()
        .map(|(i, m)| (m.name.as_str(), i))
        .collect()
}

/// The obstacles of `from` that `to` lacks or has with another mesh (matched by name).
fn differing(from: &Spatial, to: &Spatial) -> Vec<ObstacleId> {
    let names = by_name(to);
    from.meshes
        .iter()
        .filter(|m| {
            names
                .get(m.name.as_str())
                .is_none_or(|&i| !same_mesh(m, &to.meshes[i]))
        })
        .map(|m| m.id)
        .collect()
}

/// The record of sample `x` after the edit, created blank (or copied from the old record) on
/// first use, and made a sample whatever the point was before.
fn sample_record<'a>(
    next: &'a mut HashMap<[u64; 3], Option<PointInfo>>,
    points: &HashMap<[u64; 3], PointInfo>,
    x: [f64; 3],
) -> &'a mut PointInfo {
    let k = key(&x);
    let info = next
        .entry(k)
        .or_insert_with(|| points.get(&k).cloned())
        .get_or_insert_with(|| PointInfo {
            p: x,
            vertex: u32::MAX,
            round: 0,
            on: None,
            origins: SmallVec::new(),
            crossings: SmallVec::new(),
        });
    info.round = 0;
    info.on = None;
    info
}

/// `pairs` in new obstacle ids, without the pairs an obstacle of which went away.
fn remap_pairs(
    pairs: &[[ObstacleId; 2]],
    remap: &impl Fn(ObstacleId) -> Option<ObstacleId>,
) -> SmallVec<[[ObstacleId; 2]; 1]> {
    pairs
        .iter()
        .filter_map(|&[a, b]| Some([remap(a)?, remap(b)?]))
        .collect()
}

/// The box of the vertices of the tetrahedra of `mesh` whose balls meet `zone` and of their
/// neighbours (empty if the zone is), found by flooding from the tetrahedron that holds the
/// zone's centre.
fn reach_needed(mesh: &DelaunayMesh3, zone: &Zone) -> Zone {
    let mut out = Zone::empty();
    if zone.is_empty() {
        return out;
    }
    let centre: [f64; 3] = std::array::from_fn(|k| 0.5 * (zone.lo[k] + zone.hi[k]));
    let start = match mesh.locate(centre, 0) {
        Location3::Tetrahedron(t)
        | Location3::Facet { tetrahedron: t, .. }
        | Location3::Edge { tetrahedron: t, .. }
        | Location3::Vertex { tetrahedron: t, .. }
        | Location3::Outside { tetrahedron: t, .. } => t,
    };
    let pts = mesh.points();
    let mut seen = HashSet::new();
    let mut stack = vec![start];
    seen.insert(start);
    while let Some(t) = stack.pop() {
        let Some(v) = mesh.tetrahedron(t) else {
            continue;
        };
        if !zone.meets(&Ball::around(&v.map(|i| pts[i as usize]))) {
            continue;
        }
        for n in mesh.neighbors(t).unwrap_or([NO_NEIGHBOR; 4]) {
            if let Some(w) = mesh.tetrahedron(n) {
                for i in w {
                    out.add(&pts[i as usize]);
                }
                if seen.insert(n) {
                    stack.push(n);
                }
            }
        }
        for i in v {
            out.add(&pts[i as usize]);
        }
    }
    out
}

/// How much the local reach's margin grows when the local tetrahedralization is not closed.
const GROWTH: f64 = 1.25;

/// `points` along a Hilbert curve through their box.
fn hilbert_sorted(points: Vec<&PointInfo>) -> Vec<&PointInfo> {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for i in &points {
        for k in 0..3 {
            lo[k] = lo[k].min(i.p[k]);
            hi[k] = hi[k].max(i.p[k]);
        }
    }
    let cells = f64::from(1u32 << 10);
    let mut keyed: Vec<(u64, &PointInfo)> = points
        .into_iter()
        .map(|i| {
            let c: [u32; 3] = std::array::from_fn(|k| {
                let t = (i.p[k] - lo[k]) / (hi[k] - lo[k]).max(f64::MIN_POSITIVE);
                (t * cells).clamp(0.0, cells - 1.0) as u32
            });
            (finer_triangulate::order::hilbert_3d(c), i)
        })
        .collect();
    keyed.sort_by(|a, b| a.0.cmp(&b.0).then(coordinate_order(&a.1.p, &b.1.p)));
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// The facet of tetrahedron `v` opposite its vertex `k`.
fn facet(v: &[u32; 4], k: usize) -> [u32; 3] {
    std::array::from_fn(|i| v[if i < k { i } else { i + 1 }])
}

/// Whether the open half-space beyond `face` (away from `inner`) meets the box `zone`
/// (rounding counted as meeting).
fn beyond_meets(face: &[[f64; 3]; 3], inner: &[f64; 3], zone: &Zone) -> bool {
    let d1: [f64; 3] = std::array::from_fn(|k| face[1][k] - face[0][k]);
    let d2: [f64; 3] = std::array::from_fn(|k| face[2][k] - face[0][k]);
    let n = [
        d1[1] * d2[2] - d1[2] * d2[1],
        d1[2] * d2[0] - d1[0] * d2[2],
        d1[0] * d2[1] - d1[1] * d2[0],
    ];
    let side = |p: &[f64; 3]| (0..3).map(|k| n[k] * (p[k] - face[0][k])).sum::<f64>();
    let inward = side(inner);
    let scale = n.iter().map(|x| x.abs()).sum::<f64>()
        * (0..3)
            .map(|k| (zone.hi[k] - zone.lo[k]).abs() + (inner[k] - face[0][k]).abs())
            .sum::<f64>();
    (0..8).any(|c| {
        let corner: [f64; 3] = std::array::from_fn(|k| {
            if c >> k & 1 == 1 {
                zone.hi[k]
            } else {
                zone.lo[k]
            }
        });
        let s = side(&corner);
        // Beyond: opposite sign to the inner vertex, or too close to call.
        s * inward.signum() < 1e-12 * scale
    })
}

fn clamp(z: Zone, spatial: &Spatial) -> Zone {
    if z.is_empty() {
        return z;
    }
    Zone {
        lo: std::array::from_fn(|k| z.lo[k].max(spatial.bounds.min[k])),
        hi: std::array::from_fn(|k| z.hi[k].min(spatial.bounds.max[k])),
    }
}

/// Refuses an edit that changes the room itself.
fn same_room(
    old: &Spatial,
    new: &Spatial,
    old_scene: &Scene,
    new_scene: &Scene,
) -> Result<(), UpdateError> {
    if old.bounds.min != new.bounds.min || old.bounds.max != new.bounds.max {
        return Err(UpdateError::Rejected(
            "the edited scene has other bounds; decompose it afresh".into(),
        ));
    }
    if old_scene.walls != new_scene.walls {
        return Err(UpdateError::Rejected(
            "the edited scene has another walls mode; decompose it afresh".into(),
        ));
    }
    let walls = |s: &Spatial| -> Vec<(String, [f64; 3], [f64; 3])> {
        s.walls
            .iter()
            .map(|w| (w.name.clone(), w.min, w.max))
            .collect()
    };
    if walls(old) != walls(new) {
        return Err(UpdateError::Rejected(
            "the edited scene has other walls; decompose it afresh".into(),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points of a few rounds, scattered and on the faces of a cube (like samples on a box),
    /// from a small linear congruential generator.
    fn points(seed: u64) -> HashMap<[u64; 3], PointInfo> {
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut out = HashMap::new();
        for i in 0..400 {
            let mut p = [next(), next(), next()];
            if i % 2 == 0 {
                // On a face of the cube 0.3..0.6.
                let axis = i / 2 % 3;
                p = p.map(|x| 0.3 + 0.3 * x);
                p[axis] = if i % 4 == 0 { 0.3 } else { 0.6 };
            }
            let info = PointInfo {
                p,
                vertex: i as u32,
                round: (i % 5 == 0) as u32,
                on: None,
                origins: SmallVec::new(),
                crossings: SmallVec::new(),
            };
            out.insert(key(&p), info);
        }
        out
    }

    /// The tetrahedra of a tetrahedralization as sorted coordinate keys.
    fn tetrahedra(mesh: &DelaunayMesh3) -> HashSet<[[u64; 3]; 4]> {
        mesh.tetrahedra()
            .map(|(_, v)| {
                let mut k = v.map(|i| key(&mesh.points()[i as usize]));
                k.sort_unstable();
                k
            })
            .collect()
    }

    /// A local tetrahedron whose ball the grid finds empty of the points outside the reach
    /// (the closure check's test for balls that stick out) is a tetrahedron of the
    /// tetrahedralization of all points: the replay may take its fix as the rebuild's.
    #[test]
    fn a_ball_empty_of_the_points_beyond_the_reach_is_a_global_tetrahedron() {
        let mut accepted_beyond = 0;
        let mut refused = 0;
        for seed in 0..20u64 {
            let all = points(seed);
            let grid = PointGrid::new(&all, [0.0; 3], [1.0; 3]);
            let lo = 0.1 + 0.02 * (seed % 5) as f64;
            let reach = Zone {
                lo: [lo, 0.2, 0.15],
                hi: [0.75, 0.7 + 0.01 * seed as f64, 0.8],
            };
            for round in 0..2 {
                let sorted = |keep: &dyn Fn(&PointInfo) -> bool| {
                    let mut p: Vec<[f64; 3]> =
                        all.values().filter(|i| keep(i)).map(|i| i.p).collect();
                    p.sort_by(coordinate_order);
                    p
                };
                let global = DelaunayMesh3::new(&sorted(&|i| i.round <= round)).unwrap();
                let local =
                    DelaunayMesh3::new(&sorted(&|i| i.round <= round && reach.contains(&i.p)))
                        .unwrap();
                let global = tetrahedra(&global);
                for (_, v) in local.tetrahedra() {
                    let q = v.map(|i| local.points()[i as usize]);
                    let ball = Ball::around(&q);
                    if ball.inside(&reach.lo, &reach.hi) {
                        continue;
                    }
                    if grid.misses(&ball, &reach, round) {
                        accepted_beyond += 1;
                        let mut k = q.map(|p| key(&p));
                        k.sort_unstable();
                        assert!(global.contains(&k), "seed {seed}, round {round}: {q:?}");
                    } else {
                        refused += 1;
                    }
                }
            }
        }
        // Both answers were given.
        assert!(
            accepted_beyond > 0 && refused > 0,
            "{accepted_beyond} {refused}"
        );
    }
}
