//! Updating a 2D joint cover when one obstacle moves, appears or disappears, without rebuilding
//! it from the scene.
//!
//! The expensive part of a decomposition is sampling the boundaries and triangulating the
//! samples. An edit changes the samples only on the boundaries of the edited obstacle and of
//! the obstacles it touches before or after the edit (their boundary pieces are cut where they
//! meet it): the *affected* obstacles. Those are sampled again, together with the obstacles
//! touching them (whose corners cut the affected boundaries), by the same sampler a rebuild
//! uses, so the new samples are exactly a rebuild's. The triangulation
//! ([`finer_triangulate::DynamicCdt2`]) then loses the old samples and constraints of the
//! affected obstacles and gains the new ones; the perturbed constrained Delaunay triangulation
//! of a point and segment set is unique, so it ends exactly as a rebuild's triangulation.
//! Only the triangles the edit touched are classified again (free or inside an obstacle).
//!
//! The cover's cell mesh is kept in the rebuild's canonical numbering by merging the new points
//! and cells among the kept ones (`crate::numbering`), and the regions, labels, portals, `S_W`
//! and `G_A` are patched where the mesh changed (`crate::reassemble`): only the components of
//! free cells that hold a changed cell are flooded again, and the new regions and portals are
//! merged into the label and portal order. The result is the rebuild's cover bit for bit, ids
//! included; see `docs/jointcover.md` and `docs/benchmarks.md`.
//!
//! With walls `"none"`, the box sides are sampled without an owner; an obstacle touching the
//! box then changes samples this bookkeeping does not track, and the whole boundary is sampled
//! again (still without retriangulating from scratch).

use std::collections::{BTreeMap, BTreeSet, HashMap};

use smallvec::SmallVec;

use finer_triangulate::{DynamicCdt2, NO_NEIGHBOR};

use crate::build2::{free_area, planar_obstacle_infos};
use crate::cover::{JointCover, PhaseClock, Stats, assemble};
use crate::graph::{Nerve, ObstacleGraph};
use crate::mesh::{CellKind, CellMesh, NONE};
use crate::numbering::{Numbering, TriangulationEdit, cells_around};
use crate::reassemble::{Change, reassemble};
use crate::sample2::{Interior, key, sample};
use crate::scene::{
    Geometry, ObstacleId, Planar, Polygon, PolygonEdit, Scene, WallsMode, apply_edit, move_in_place,
};
use crate::{CoverError, DecomposeOptions};

/// Why an update was refused or failed. A refused update leaves the cover as it was.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum UpdateError {
    /// [`IncrementalCover2`] needs a 2D scene.
    #[error("this incremental cover needs a 2D scene")]
    NotPlanar,
    /// [`crate::IncrementalCover3`] needs a 3D scene.
    #[error("this incremental cover needs a 3D scene")]
    NotSpatial,
    /// No obstacle (polygon; walls cannot be edited) has this id.
    #[error("there is no obstacle with id {0}")]
    UnknownObstacle(u32),
    /// The edited scene would be invalid (overlap, outside the bounds, not simple, ...).
    #[error("{0}")]
    Rejected(String),
    /// Building the cover failed.
    #[error(transparent)]
    Cover(#[from] CoverError),
}

/// What the last update did, for benchmarks and tests.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UpdateStats {
    /// Obstacles (walls included) whose boundary was sampled again.
    pub affected: Vec<ObstacleId>,
    /// Whether the whole boundary was sampled again (walls `"none"`, obstacle touching the box).
    pub resampled_everything: bool,
    /// Sample points removed from and inserted into the triangulation.
    pub points_removed: usize,
    /// Sample points inserted.
    pub points_inserted: usize,
    /// Triangle slots the edit created, destroyed or changed.
    pub triangles_changed: usize,
    /// Seconds spent before assembling the regions (sampling, triangulation edits,
    /// classification) and assembling them.
    pub seconds_local: f64,
    /// Seconds spent assembling regions, labels and portals.
    pub seconds_assemble: f64,
    /// Seconds spent in each step, in order.
    pub phases: Vec<(&'static str, f64)>,
}

/// A 2D joint cover that follows obstacle edits (see the module documentation).
#[derive(Debug, Clone)]
pub struct IncrementalCover2 {
    walls: WallsMode,
    h: f64,
    plane: Planar,
    tracked: Tracked,
    cover: JointCover,
    /// Triangulation vertices and slots against the cover's point and cell numbers.
    numbering: Numbering,
    /// The regions' adjacency sets, for `G_A`.
    nerve: Nerve,
    last: UpdateStats,
}

/// The triangulation with what each vertex, constraint and triangle means.
#[derive(Debug, Clone)]
struct Tracked {
    cdt: DynamicCdt2,
    /// Owners of each vertex (by vertex id; empty for removed vertices and box-only samples).
    owners: Vec<SmallVec<[ObstacleId; 2]>>,
    /// Live vertex at each sample position.
    at: HashMap<[u64; 2], u32>,
    /// Constrained boundary pieces, directed as sampled, with their owners' sides.
    pieces: BTreeMap<(u32, u32), PieceOwners>,
    /// What fills each triangle slot.
    kind: Vec<CellKind>,
}

/// Triangulation vertices and constrained pieces (vertex pairs, directed as sampled) of some
/// boundaries.
type BoundarySamples = (Vec<u32>, Vec<(u32, u32)>);

/// The owners of a boundary piece with the side of each one's interior.
type PieceOwners = SmallVec<[(ObstacleId, Interior); 2]>;

impl IncrementalCover2 {
    /// Decomposes a 2D scene, keeping what later updates need. The resolution stays fixed for
    /// the life of the cover (the default is taken from the scene as given).
    ///
    /// # Errors
    /// The scene is 3D, the resolution is bad, or the triangulation fails.
    pub fn new(scene: &Scene, options: &DecomposeOptions) -> Result<Self, UpdateError> {
        let Geometry::Planar(plane) = &scene.geometry else {
            return Err(UpdateError::NotPlanar);
        };
        let h = crate::resolution(scene, options)?;
        let started = std::time::Instant::now();
        let samples = sample(plane, scene.walls, h);
        let segments: Vec<[u32; 2]> = samples.segments.iter().map(|s| s.ends).collect();
        let (cdt, ids) =
            DynamicCdt2::new(&samples.points, &segments).map_err(CoverError::Triangulation)?;
        let mut tracked = Tracked {
            owners: vec![SmallVec::new(); cdt.point_count()],
            at: HashMap::with_capacity(samples.points.len()),
            pieces: BTreeMap::new(),
            kind: vec![CellKind::Free; cdt.slot_count()],
            cdt,
        };
        for (i, p) in samples.points.iter().enumerate() {
            let v = ids[i];
            tracked.owners[v as usize] = samples.owners[i].clone();
            tracked.at.insert(key(p), v);
        }
        for s in &samples.segments {
            tracked.pieces.insert(
                (ids[s.ends[0] as usize], ids[s.ends[1] as usize]),
                s.owners.clone(),
            );
        }
        let all: Vec<u32> = tracked.cdt.triangles().collect();
        tracked.classify(&all);
        let local = started.elapsed().as_secs_f64();
        let (cover, numbering) = tracked.cover(plane, h, started)?;
        let nerve = Nerve::new(cover.regions.iter().map(|r| r.label.obstacles.as_slice()));
        let last = UpdateStats {
            resampled_everything: true,
            points_inserted: samples.points.len(),
            triangles_changed: all.len(),
            seconds_local: local,
            seconds_assemble: started.elapsed().as_secs_f64() - local,
            ..UpdateStats::default()
        };
        Ok(IncrementalCover2 {
            walls: scene.walls,
            h,
            plane: plane.clone(),
            tracked,
            cover,
            numbering,
            nerve,
            last,
        })
    }

    /// The current joint cover.
    pub fn cover(&self) -> &JointCover {
        &self.cover
    }

    /// The current scene geometry.
    pub fn plane(&self) -> &Planar {
        &self.plane
    }

    /// The sampling resolution.
    pub fn resolution(&self) -> f64 {
        self.h
    }

    /// What the last update (or the construction) did.
    pub fn last_update(&self) -> &UpdateStats {
        &self.last
    }

    /// Translates obstacle `id` by `delta`.
    ///
    /// # Errors
    /// `id` is not a polygon obstacle, or the moved obstacle would overlap another one or
    /// leave the bounds (the cover is then unchanged).
    pub fn move_obstacle(&mut self, id: ObstacleId, delta: [f64; 2]) -> Result<(), UpdateError> {
        let index = self.polygon_index(id)?;
        self.edit(PolygonEdit::Move { index, delta })
    }

    /// Adds a polygon obstacle (after the existing ones, so it gets the next id and the walls'
    /// ids move up by one). Returns its id.
    ///
    /// # Errors
    /// The name is taken, or the polygon is not simple, overlaps an obstacle or leaves the
    /// bounds.
    pub fn add_obstacle(
        &mut self,
        name: &str,
        vertices: &[[f64; 2]],
    ) -> Result<ObstacleId, UpdateError> {
        self.edit(PolygonEdit::Add {
            name: name.to_string(),
            vertices: vertices.to_vec(),
        })?;
        Ok(ObstacleId(self.plane.polygons.len() as u32))
    }

    /// Removes obstacle `id` (later obstacles' and the walls' ids move down by one).
    ///
    /// # Errors
    /// `id` is not a polygon obstacle.
    pub fn remove_obstacle(&mut self, id: ObstacleId) -> Result<(), UpdateError> {
        let index = self.polygon_index(id)?;
        self.edit(PolygonEdit::Remove { index })
    }

    fn polygon_index(&self, id: ObstacleId) -> Result<usize, UpdateError> {
        let i = (id.0 as usize).wrapping_sub(1);
        if i < self.plane.polygons.len() {
            Ok(i)
        } else {
            Err(UpdateError::UnknownObstacle(id.0))
        }
    }

    fn edit(&mut self, edit: PolygonEdit) -> Result<(), UpdateError> {
        let started = std::time::Instant::now();
        // The walk index is a copy of the cells the edit changes in place: drop it, and let
        // the walks after the edit decide afresh when a new one pays.
        self.cover.forget_walks();
        let mut clock = PhaseClock::start();
        let n_old = self.plane.polygons.len();
        // A move edits the scene in place; adding and removing renumber, so they copy it.
        let (before, placed) = match edit {
            PolygonEdit::Move { index, delta } => {
                let old = self.plane.polygons.get(index).cloned();
                let touching = self.plane.touching.clone();
                let placed =
                    move_in_place(&mut self.plane, index, delta).map_err(UpdateError::Rejected)?;
                let polygon = old.ok_or(UpdateError::UnknownObstacle(index as u32 + 1))?;
                (Before::Moved { polygon, touching }, Some(placed))
            }
            _ => {
                let (plane, placed) =
                    apply_edit(&self.plane, &edit).map_err(UpdateError::Rejected)?;
                (
                    Before::Whole(std::mem::replace(&mut self.plane, plane)),
                    placed,
                )
            }
        };
        clock.lap("scene edit");
        // The affected obstacles, in old ids: the edited one and everything it touches before
        // or after; then in new ids.
        let edited_old = match edit {
            PolygonEdit::Move { index, .. } | PolygonEdit::Remove { index } => {
                Some(ObstacleId(index as u32 + 1))
            }
            PolygonEdit::Add { .. } => None,
        };
        let mut affected_new: BTreeSet<ObstacleId> = BTreeSet::new();
        if let Some(p) = placed {
            affected_new.insert(p);
            affected_new.extend(partners(&self.plane.touching, p));
        }
        if let Some(e) = edited_old {
            for q in partners(before.touching(), e) {
                if let Some(q) = edit.renumber(q, n_old) {
                    affected_new.insert(q);
                }
            }
        }
        let mut affected_old: BTreeSet<ObstacleId> = affected_new
            .iter()
            .filter_map(|&a| edit.original_id(a, n_old))
            .collect();
        affected_old.extend(edited_old);
        let bounds = self.plane.bounds;
        let touches_box = |poly: Option<&Polygon>| {
            poly.is_some_and(|poly| {
                poly.vertices
                    .iter()
                    .any(|v| (0..2).any(|k| v[k] == bounds.min[k] || v[k] == bounds.max[k]))
            })
        };
        let everything = self.walls == WallsMode::None
            && (touches_box(edited_old.and_then(|id| before.polygon(&self.plane, id)))
                || touches_box(placed.and_then(|id| self.plane.polygon(id))));

        // 1. The old samples of the affected boundaries (old ids): the old scene's ring
        //    around them sampled again gives them bit for bit (as the triangulation holds
        //    them); if anything is amiss, or with everything affected, scan for them.
        let found = if everything {
            None
        } else {
            let mut ring_old = affected_old.clone();
            for &a in &affected_old {
                ring_old.extend(partners(before.touching(), a));
            }
            self.tracked.samples_of(
                &before.sub_plane(&self.plane, &ring_old),
                self.walls,
                self.h,
                &affected_old,
            )
        };
        let (old_vertices, old_pieces) = match found {
            Some(found) => found,
            None => self
                .tracked
                .scan_samples(everything, |o| affected_old.contains(&o)),
        };
        clock.lap("old samples");

        // 2. Their new samples, by the rebuild's sampler, over the affected obstacles and
        //    those touching them.
        let mut ring = affected_new.clone();
        for &a in &affected_new {
            ring.extend(partners(&self.plane.touching, a));
        }
        let local = if everything {
            sample(&self.plane, self.walls, self.h)
        } else {
            sample(&sub_plane(&self.plane, &ring), self.walls, self.h)
        };
        let in_new_scope =
            |owners: &[ObstacleId]| everything || owners.iter().any(|o| affected_new.contains(o));
        let new_points: BTreeMap<[u64; 2], usize> = (0..local.points.len())
            .filter(|&i| in_new_scope(&local.owners[i]))
            .map(|i| (key(&local.points[i]), i))
            .collect();
        let new_pieces: BTreeMap<([u64; 2], [u64; 2]), usize> = local
            .segments
            .iter()
            .enumerate()
            .filter(|(_, s)| everything || s.owners.iter().any(|(id, _)| affected_new.contains(id)))
            .map(|(i, s)| {
                let [a, b] = s.ends.map(|e| key(&local.points[e as usize]));
                ((a, b), i)
            })
            .collect();
        clock.lap("sampling");

        // Renumber what is kept (ids are shifted by adding or removing an obstacle). Vertices
        // that lose the removed obstacle change owners; triangles inside it become free
        // without the triangulation noticing, so they count as changed.
        let mut owner_changed: Vec<u32> = Vec::new();
        let mut kind_changed: Vec<u32> = Vec::new();
        let renumbered = !matches!(edit, PolygonEdit::Move { .. });
        if renumbered {
            let moves = |o: &ObstacleId| edit.renumber(*o, n_old) != Some(*o);
            for (v, list) in self.tracked.owners.iter_mut().enumerate() {
                if !list.iter().any(moves) {
                    continue;
                }
                let before = list.len();
                list.retain(|o| edit.renumber(*o, n_old).is_some());
                if list.len() != before {
                    owner_changed.push(v as u32);
                }
                for o in list.iter_mut() {
                    *o = edit.renumber(*o, n_old).unwrap_or(*o);
                }
            }
            for list in self.tracked.pieces.values_mut() {
                if !list.iter().any(|(o, _)| moves(o)) {
                    continue;
                }
                list.retain(|(o, _)| edit.renumber(*o, n_old).is_some());
                for (o, _) in list.iter_mut() {
                    *o = edit.renumber(*o, n_old).unwrap_or(*o);
                }
            }
            for (t, k) in self.tracked.kind.iter_mut().enumerate() {
                if let CellKind::Obstacle(o) = *k {
                    *k = match edit.renumber(o, n_old) {
                        Some(o) => CellKind::Obstacle(o),
                        None => {
                            kind_changed.push(t as u32);
                            CellKind::Free
                        }
                    };
                }
            }
            renumber_cover(&mut self.cover, &edit, n_old);
        }

        // 3. Edit the triangulation: drop old pieces and samples the rebuild would not have,
        //    then add the new ones.
        self.tracked.cdt.track_changes();
        let point_key = |cdt: &DynamicCdt2, v: u32| key(&cdt.point(v));
        for (a, b) in old_pieces {
            let k = (
                point_key(&self.tracked.cdt, a),
                point_key(&self.tracked.cdt, b),
            );
            if !new_pieces.contains_key(&k) {
                self.tracked.cdt.remove_segment(a, b);
                self.tracked.pieces.remove(&(a, b));
            }
        }
        let mut removed = 0;
        let mut removed_vertices: Vec<u32> = Vec::new();
        let mut inserted_vertices: Vec<u32> = Vec::new();
        for v in old_vertices {
            let k = point_key(&self.tracked.cdt, v);
            if new_points.contains_key(&k) {
                continue;
            }
            // Every constraint at a removed sample belongs to an affected boundary and went
            // above, unless it is shared with an unaffected obstacle (then the sample stays).
            self.tracked.cdt.remove_point(v).map_err(|e| {
                CoverError::Internal(format!("removing a sample of an edited obstacle: {e}"))
            })?;
            self.tracked.at.remove(&k);
            self.tracked.owners[v as usize].clear();
            removed_vertices.push(v);
            removed += 1;
        }
        let mut inserted = 0;
        let mut vertex_of_local = vec![u32::MAX; local.points.len()];
        for (k, &i) in &new_points {
            let v = match self.tracked.at.get(k) {
                Some(&v) => v,
                None => {
                    let v = self
                        .tracked
                        .cdt
                        .insert_point(local.points[i])
                        .map_err(|e| CoverError::Internal(format!("inserting a sample: {e}")))?;
                    self.tracked.at.insert(*k, v);
                    if self.tracked.owners.len() <= v as usize {
                        self.tracked.owners.resize(v as usize + 1, SmallVec::new());
                    }
                    inserted_vertices.push(v);
                    inserted += 1;
                    v
                }
            };
            if self.tracked.owners[v as usize] != local.owners[i] {
                owner_changed.push(v);
            }
            self.tracked.owners[v as usize] = local.owners[i].clone();
            vertex_of_local[i] = v;
        }
        for &i in new_pieces.values() {
            let s = &local.segments[i];
            let [a, b] = s.ends.map(|e| vertex_of_local[e as usize]);
            if a == u32::MAX || b == u32::MAX {
                return Err(
                    CoverError::Internal("a new boundary piece lost its end".into()).into(),
                );
            }
            if !self.tracked.pieces.contains_key(&(a, b)) {
                self.tracked.cdt.insert_segment(a, b).map_err(|e| {
                    CoverError::Internal(format!("constraining a boundary piece: {e}"))
                })?;
            }
            self.tracked.pieces.insert((a, b), s.owners.clone());
        }
        clock.lap("triangulation edits");
        let mut changed = self.tracked.cdt.take_changes();
        if !kind_changed.is_empty() {
            changed.extend(kind_changed);
            changed.sort_unstable();
            changed.dedup();
        }
        self.tracked
            .kind
            .resize(self.tracked.cdt.slot_count(), CellKind::Free);
        self.tracked.classify(&changed);
        clock.lap("classification");
        let local_seconds = started.elapsed().as_secs_f64();

        // 4. The cover's mesh, in canonical numbering, then its regions, portals and
        //    complexes, patched where the mesh changed.
        owner_changed.sort_unstable();
        owner_changed.dedup();
        owner_changed.retain(|&v| {
            self.tracked.cdt.is_vertex(v) && inserted_vertices.binary_search(&v).is_err()
        });
        inserted_vertices.sort_unstable();
        let delta = self.numbering.update(
            &mut self.cover,
            &TriangulationEdit {
                cdt: &self.tracked.cdt,
                owners: &self.tracked.owners,
                kind: &self.tracked.kind,
                changed: &changed,
                removed_vertices: &removed_vertices,
                inserted_vertices: &inserted_vertices,
                owner_changed: &owner_changed,
            },
            &mut clock,
        );
        clock.lap("numbering: neighbours of new cells");
        let mut set_changed_cells = Vec::new();
        for &v in &owner_changed {
            let Some(slot) = self.tracked.slot_at(v) else {
                continue;
            };
            let (c, p) = (
                self.numbering.cell_of_slot[slot as usize],
                self.numbering.point_of_vertex[v as usize],
            );
            if c != NONE && p != NONE {
                set_changed_cells.extend(cells_around(&self.cover.mesh, c, p));
            }
        }
        set_changed_cells.sort_unstable();
        set_changed_cells.dedup();
        clock.lap("cells with new owners");
        reassemble(
            &mut self.cover,
            &mut self.nerve,
            &Change {
                cells: &delta.cells,
                removed_regions: &delta.removed_regions,
                set_changed_cells: &set_changed_cells,
            },
            !renumbered,
            &mut clock,
        );
        if renumbered {
            self.cover.obstacles = planar_obstacle_infos(&self.plane);
            self.nerve = Nerve::new(
                self.cover
                    .regions
                    .iter()
                    .map(|r| r.label.obstacles.as_slice()),
            );
            self.cover.obstacle_graph = ObstacleGraph {
                vertices: self.cover.obstacles.iter().map(|o| o.id).collect(),
                simplices: self.nerve.maximal_sets(),
            };
        }
        self.cover.free_measure = free_area(&self.plane);
        self.cover.stats = Stats {
            seconds: started.elapsed().as_secs_f64(),
            points: self.cover.mesh.points.len(),
            simplices: self.cover.mesh.cells.len(),
            refinement_rounds: 0,
            phases: Vec::new(),
        };
        clock.lap("scene figures");
        self.cover.stats.phases = clock.phases.clone();
        self.last = UpdateStats {
            affected: affected_new.into_iter().collect(),
            resampled_everything: everything,
            points_removed: removed,
            points_inserted: inserted,
            triangles_changed: changed.len(),
            seconds_local: local_seconds,
            seconds_assemble: started.elapsed().as_secs_f64() - local_seconds,
            phases: clock.phases,
        };
        Ok(())
    }
}

/// Renumbers the obstacle ids in a cover after adding or removing an obstacle (the removed
/// obstacle's id stays where it is: everything holding it is rebuilt).
fn renumber_cover(cover: &mut JointCover, edit: &PolygonEdit, n_old: usize) {
    let map = |o: ObstacleId| edit.renumber(o, n_old).unwrap_or(o);
    for o in &mut cover.mesh.owner_ids {
        *o = map(*o);
    }
    for k in &mut cover.mesh.kind {
        if let CellKind::Obstacle(o) = *k {
            *k = CellKind::Obstacle(map(o));
        }
    }
    for r in &mut cover.regions {
        for o in &mut r.label.obstacles {
            *o = map(*o);
        }
    }
}

/// The scene before an edit, as far as the update needs it.
enum Before {
    /// All of it (adding and removing renumber obstacles, so they copy the scene).
    Whole(Planar),
    /// A move changed one polygon in place: that polygon as it was, and the touching pairs.
    Moved {
        polygon: Polygon,
        touching: Vec<[ObstacleId; 2]>,
    },
}

impl Before {
    /// The touching pairs before the edit.
    fn touching(&self) -> &[[ObstacleId; 2]] {
        match self {
            Before::Whole(p) => &p.touching,
            Before::Moved { touching, .. } => touching,
        }
    }

    /// Polygon `id` before the edit.
    fn polygon<'a>(&'a self, now: &'a Planar, id: ObstacleId) -> Option<&'a Polygon> {
        match self {
            Before::Whole(p) => p.polygon(id),
            Before::Moved { polygon, .. } if polygon.id == id => Some(polygon),
            Before::Moved { .. } => now.polygon(id),
        }
    }

    /// [`sub_plane`] of the scene before the edit.
    fn sub_plane(&self, now: &Planar, ring: &BTreeSet<ObstacleId>) -> Planar {
        match self {
            Before::Whole(p) => sub_plane(p, ring),
            Before::Moved { polygon, .. } => {
                let mut polygons: Vec<Polygon> = now
                    .polygons
                    .iter()
                    .filter(|p| ring.contains(&p.id))
                    .cloned()
                    .collect();
                for p in &mut polygons {
                    if p.id == polygon.id {
                        *p = polygon.clone();
                    }
                }
                let walls = now
                    .walls
                    .iter()
                    .filter(|w| ring.contains(&w.id))
                    .cloned()
                    .collect();
                Planar::new(now.bounds, polygons, walls, Vec::new())
            }
        }
    }
}

/// The part of `plane` made of the obstacles in `ring` (same bounds, no touching pairs: the
/// sampler does not use them).
fn sub_plane(plane: &Planar, ring: &BTreeSet<ObstacleId>) -> Planar {
    Planar::new(
        plane.bounds,
        plane
            .polygons
            .iter()
            .filter(|p| ring.contains(&p.id))
            .cloned()
            .collect(),
        plane
            .walls
            .iter()
            .filter(|w| ring.contains(&w.id))
            .cloned()
            .collect(),
        Vec::new(),
    )
}

impl Tracked {
    /// The vertices and constrained pieces of the boundaries of `affected`, from `sub` (the
    /// scene around them) sampled again; `None` if a sample or piece is not in the
    /// triangulation.
    fn samples_of(
        &self,
        sub: &Planar,
        walls: WallsMode,
        h: f64,
        affected: &BTreeSet<ObstacleId>,
    ) -> Option<BoundarySamples> {
        let old = sample(sub, walls, h);
        let vertex: Vec<Option<u32>> = old
            .points
            .iter()
            .map(|p| self.at.get(&key(p)).copied())
            .collect();
        let mut vertices = Vec::new();
        for (i, owners) in old.owners.iter().enumerate() {
            if owners.iter().any(|o| affected.contains(o)) {
                vertices.push(vertex[i]?);
            }
        }
        let mut pieces = Vec::new();
        for s in &old.segments {
            if s.owners.iter().any(|(o, _)| affected.contains(o)) {
                let [a, b] = s.ends.map(|e| vertex[e as usize]);
                let piece = (a?, b?);
                if !self.pieces.contains_key(&piece) {
                    return None;
                }
                pieces.push(piece);
            }
        }
        vertices.sort_unstable();
        vertices.dedup();
        pieces.sort_unstable();
        pieces.dedup();
        Some((vertices, pieces))
    }

    /// The vertices and constrained pieces with an owner `in_scope` (all of them with
    /// `all`), by scanning them all.
    fn scan_samples(&self, all: bool, in_scope: impl Fn(ObstacleId) -> bool) -> BoundarySamples {
        let vertices = (0..self.owners.len() as u32)
            .filter(|&v| {
                self.cdt.is_vertex(v)
                    && (all || self.owners[v as usize].iter().any(|&o| in_scope(o)))
            })
            .collect();
        let pieces = self
            .pieces
            .iter()
            .filter(|(_, o)| all || o.iter().any(|&(id, _)| in_scope(id)))
            .map(|(&k, _)| k)
            .collect();
        (vertices, pieces)
    }

    /// A live triangle slot with vertex `v`.
    fn slot_at(&self, v: u32) -> Option<u32> {
        let from = self
            .pieces
            .range((v, 0)..=(v, u32::MAX))
            .next()
            .map(|(&k, _)| k);
        if let Some((a, b)) = from
            && let Some((t, _)) = self.cdt.edge(a, b).or_else(|| self.cdt.edge(b, a))
        {
            return Some(t);
        }
        self.cdt
            .triangles()
            .find(|&t| self.cdt.triangle(t).is_some_and(|tv| tv.contains(&v)))
    }

    /// Classifies the live triangles among `changed` as free or inside an obstacle. Changed
    /// triangles joined by unconstrained edges form groups inside one face of the constraint
    /// arrangement: a group is inside the obstacle on whose interior side one of its
    /// constrained edges lies, else it has the kind of an unchanged neighbour, else it is free.
    fn classify(&mut self, changed: &[u32]) {
        let live: Vec<u32> = changed
            .iter()
            .copied()
            .filter(|&t| self.cdt.triangle(t).is_some())
            .collect();
        let mut pending: BTreeSet<u32> = live.iter().copied().collect();
        let mut group = Vec::new();
        for &start in &live {
            if !pending.remove(&start) {
                continue;
            }
            group.clear();
            group.push(start);
            let mut found: Option<CellKind> = None;
            let mut inherited: Option<CellKind> = None;
            let mut i = 0;
            while i < group.len() {
                let t = group[i];
                i += 1;
                let (Some(v), nb) = (self.cdt.triangle(t), self.cdt.neighbors(t)) else {
                    continue;
                };
                for k in 0..3 {
                    if self.cdt.is_constrained(t, k) {
                        if found.is_none() {
                            found = self.interior_owner(v[(k + 1) % 3], v[(k + 2) % 3]);
                        }
                        continue;
                    }
                    let u = nb[k];
                    if u == NO_NEIGHBOR {
                        continue;
                    }
                    if pending.remove(&u) {
                        group.push(u);
                    } else if inherited.is_none() && !changed_contains(changed, u) {
                        inherited = Some(self.kind[u as usize]);
                    }
                }
            }
            let kind = found.or(inherited).unwrap_or(CellKind::Free);
            for &t in &group {
                self.kind[t as usize] = kind;
            }
        }
    }

    /// The obstacle whose interior lies left of the constrained edge `u → w`, if any.
    fn interior_owner(&self, u: u32, w: u32) -> Option<CellKind> {
        if let Some(o) = self.pieces.get(&(u, w))
            && let Some((id, _)) = o.iter().find(|(_, s)| *s == Interior::Left)
        {
            return Some(CellKind::Obstacle(*id));
        }
        if let Some(o) = self.pieces.get(&(w, u))
            && let Some((id, _)) = o.iter().find(|(_, s)| *s == Interior::Right)
        {
            return Some(CellKind::Obstacle(*id));
        }
        None
    }

    /// The cover of the current triangulation, numbered canonically, with regions, labels and
    /// portals as in a rebuild; and the numbering.
    fn cover(
        &self,
        plane: &Planar,
        h: f64,
        started: std::time::Instant,
    ) -> Result<(JointCover, Numbering), CoverError> {
        let n_slots = self.cdt.slot_count();
        let mut cell_of_slot = vec![NONE; n_slots];
        let mut slots = Vec::new();
        for t in self.cdt.triangles() {
            cell_of_slot[t as usize] = slots.len() as u32;
            slots.push(t);
        }
        let mut point_of_vertex = vec![NONE; self.cdt.point_count()];
        let mut vertices = Vec::new();
        let mut points = Vec::new();
        let mut owners: Vec<&[ObstacleId]> = Vec::new();
        for v in 0..self.cdt.point_count() as u32 {
            if self.cdt.is_vertex(v) {
                point_of_vertex[v as usize] = points.len() as u32;
                vertices.push(v);
                let p = self.cdt.point(v);
                points.push([p[0], p[1], 0.0]);
                owners.push(
                    self.owners
                        .get(v as usize)
                        .map_or(&[][..], |o| o.as_slice()),
                );
            }
        }
        let mut cells = Vec::with_capacity(slots.len());
        let mut neighbors = Vec::with_capacity(slots.len());
        let mut kind = Vec::with_capacity(slots.len());
        for &t in &slots {
            let v = self
                .cdt
                .triangle(t)
                .ok_or_else(|| CoverError::Internal("a live triangle vanished".into()))?;
            let v = v.map(|x| point_of_vertex[x as usize]);
            let n = self.cdt.neighbors(t).map(|u| {
                if u == NO_NEIGHBOR {
                    NONE
                } else {
                    cell_of_slot[u as usize]
                }
            });
            cells.push([v[0], v[1], v[2], NONE]);
            neighbors.push([n[0], n[1], n[2], NONE]);
            kind.push(self.kind[t as usize]);
        }
        let (owner_start, owner_ids) = CellMesh::pack_owners(&owners);
        let (mesh, point_order, cell_order) =
            crate::canonical::canonical_planar_with_orders(CellMesh {
                dim: 2,
                points,
                cells,
                neighbors,
                kind,
                owner_start,
                owner_ids,
            });
        let stats = Stats {
            seconds: 0.0,
            points: mesh.points.len(),
            simplices: mesh.cells.len(),
            refinement_rounds: 0,
            phases: Vec::new(),
        };
        let bounds = (
            [plane.bounds.min[0], plane.bounds.min[1], 0.0],
            [plane.bounds.max[0], plane.bounds.max[1], 0.0],
        );
        let mut cover = assemble(
            mesh,
            planar_obstacle_infos(plane),
            h,
            bounds,
            free_area(plane),
            stats,
            None,
        );
        cover.stats.seconds = started.elapsed().as_secs_f64();
        let numbering = Numbering::from_parts(
            self.cdt.point_count(),
            n_slots,
            point_order.iter().map(|&i| vertices[i as usize]).collect(),
            cell_order.iter().map(|&c| slots[c as usize]).collect(),
        );
        Ok((cover, numbering))
    }
}

/// Whether the sorted slot list holds `t`.
fn changed_contains(changed: &[u32], t: u32) -> bool {
    changed.binary_search(&t).is_ok()
}

/// The obstacles touching `id`.
fn partners(touching: &[[ObstacleId; 2]], id: ObstacleId) -> impl Iterator<Item = ObstacleId> + '_ {
    touching.iter().filter_map(move |&[a, b]| {
        if a == id {
            Some(b)
        } else if b == id {
            Some(a)
        } else {
            None
        }
    })
}
