//! The joint cover `JC(W)` (paper Definition `def:jhjc`): labelled free regions, the portals
//! between them, the region complex `S_W` and the obstacle adjacency complex `G_A`.

use std::collections::BTreeMap;

use num_bigint::BigInt;

use crate::assembly_memo::AssemblyMemo;
use crate::graph::edge_cycles;
use crate::graph::{ObstacleGraph, RegionComplex};
use crate::label::{RegionLabel, paper_label};
use crate::mesh::{CellMesh, NONE};
use crate::regions::{
    RawRegion, SetTable, absorb_fragments, cell_sets_remembering, flood_regions_remembering,
};
use crate::scene::ObstacleId;

/// Index of a region in [`JointCover::regions`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RegionId(pub u32);

/// Index of a portal in [`JointCover::portals`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PortalId(pub u32);

/// A free region: a face-connected set of free cells with one adjacency set (in 3D, plus any
/// absorbed sampling fragments, whose cells have smaller sets), with Euler characteristic 1.
#[derive(Debug, Clone)]
pub struct Region {
    /// Its index.
    pub id: RegionId,
    /// finer's label: the adjacency set and an index among regions sharing it.
    pub label: RegionLabel,
    /// Area (2D) or volume (3D).
    pub measure: f64,
    /// Measure-weighted centroid.
    pub centroid: [f64; 3],
    /// Number of cells.
    pub cells: usize,
    /// Whether its Euler characteristic is 1 (always, unless splitting gave up).
    pub contractible: bool,
    /// Whether it is a part of a non-contractible component that was split.
    pub split: bool,
    /// How many of its cells were absorbed from *sampling fragments* (3D): cut-off pieces of
    /// another region with a smaller adjacency set (docs/jointcover.md, "Regions"). 0 in 2D.
    pub absorbed: usize,
    /// For a region enclosed by its single obstacle (a cavity), its 1-based hole number.
    pub hole: Option<u32>,
    /// Portals on its boundary, ascending.
    pub portals: Vec<PortalId>,
}

impl Region {
    /// The obstacles it is adjacent to.
    pub fn obstacles(&self) -> &[ObstacleId] {
        &self.label.obstacles
    }

    /// The paper's label of this region in a scene of `obstacle_count` obstacles (see
    /// [`crate::label`]; not unique). Computed on demand: for thousands of obstacles the
    /// Gödel numbers have thousands of digits.
    pub fn paper_label(&self, obstacle_count: usize) -> BigInt {
        paper_label(&self.label.obstacles, obstacle_count, self.hole)
    }
}

/// A portal: one connected component of the free boundary shared by two regions.
#[derive(Debug, Clone)]
pub struct Portal {
    /// Its index.
    pub id: PortalId,
    /// The two regions, smaller id first.
    pub regions: [RegionId; 2],
    /// Its faces, as (cell on the `regions[0]` side, face index in that cell).
    pub faces: Vec<(u32, u8)>,
    /// The longest Delaunay edge of its faces: the widest gap a body can use through it.
    pub width: f64,
    /// Measure-weighted centroid of its faces.
    pub centroid: [f64; 3],
}

/// An obstacle as the cover reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleInfo {
    /// Its id.
    pub id: ObstacleId,
    /// Its name.
    pub name: String,
}

/// Timing and size figures of a decomposition.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Wall-clock seconds to build.
    pub seconds: f64,
    /// Triangulation vertices.
    pub points: usize,
    /// Cells (triangles or tetrahedra), free and obstacle.
    pub simplices: usize,
    /// Conforming refinement rounds (3D; 0 in 2D).
    pub refinement_rounds: usize,
    /// Seconds spent in each phase, in order.
    pub phases: Vec<(&'static str, f64)>,
}

/// Records phase durations.
pub(crate) struct PhaseClock {
    last: std::time::Instant,
    pub(crate) phases: Vec<(&'static str, f64)>,
}

impl PhaseClock {
    pub(crate) fn start() -> Self {
        PhaseClock {
            last: std::time::Instant::now(),
            phases: Vec::new(),
        }
    }

    pub(crate) fn lap(&mut self, name: &'static str) {
        let now = std::time::Instant::now();
        self.phases.push((name, (now - self.last).as_secs_f64()));
        self.last = now;
    }
}

/// The joint cover of a scene.
#[derive(Debug, Clone)]
pub struct JointCover {
    /// The cells, their kinds and vertex owners.
    pub mesh: CellMesh,
    /// Region of each cell (`NONE` for obstacle cells).
    pub region_of: Vec<u32>,
    /// Portal of each cell face (`NONE` where the face is not on a portal).
    pub face_portal: Vec<[u32; 4]>,
    /// Regions in label order.
    pub regions: Vec<Region>,
    /// Portals ordered by region pair, then position.
    pub portals: Vec<Portal>,
    /// The region complex `S_W`.
    pub complex: RegionComplex,
    /// The obstacle adjacency complex `G_A`.
    pub obstacle_graph: ObstacleGraph,
    /// Obstacles and walls, by id.
    pub obstacles: Vec<ObstacleInfo>,
    /// Sampling resolution used.
    pub resolution: f64,
    /// The workspace box (z from 0 to 0 in 2D).
    pub bounds: ([f64; 3], [f64; 3]),
    /// Measure of the free space (the box minus the obstacles).
    pub free_measure: f64,
    /// Build figures.
    pub stats: Stats,
    /// Walk-only copy of `mesh`, `region_of`, `face_portal` and the portals' directions, built
    /// once walks have earned it (`crate::walk`). Code that edits those in place must reset it
    /// (`JointCover::forget_walks`).
    pub(crate) walks: crate::walk::Walks,
}

impl JointCover {
    /// 2 or 3.
    pub fn dim(&self) -> usize {
        self.mesh.dim
    }

    /// The region of a cell, if it is free.
    pub fn cell_region(&self, cell: u32) -> Option<RegionId> {
        match self.region_of.get(cell as usize) {
            Some(&r) if r != NONE => Some(RegionId(r)),
            _ => None,
        }
    }

    /// The region with this label, if any.
    pub fn region_by_label(&self, label: &RegionLabel) -> Option<&Region> {
        self.regions.iter().find(|r| &r.label == label)
    }

    /// The portals between two regions (in either order).
    pub fn portals_between(&self, a: RegionId, b: RegionId) -> impl Iterator<Item = &Portal> {
        let key = [a.min(b), a.max(b)];
        self.portals.iter().filter(move |p| p.regions == key)
    }
}

/// Turns a marked cell mesh into a joint cover (everything but the scene-dependent fields,
/// which the caller fills in); with a `memo` of an earlier flood of the mesh before an edit,
/// only the components that changed are checked and split again (and the memo follows).
pub(crate) fn assemble(
    mesh: CellMesh,
    obstacles: Vec<ObstacleInfo>,
    resolution: f64,
    bounds: ([f64; 3], [f64; 3]),
    free_measure: f64,
    stats: Stats,
    memo: Option<&mut AssemblyMemo>,
) -> JointCover {
    let mut stats = stats;
    let mut clock = PhaseClock::start();
    let mut table = SetTable::default();
    let mut memo = memo;
    let set_of = cell_sets_remembering(&mesh, &mut table, memo.as_deref().map(|m| &m.flood));
    clock.lap("adjacency sets");
    let raw = flood_regions_remembering(&mesh, &set_of, memo.as_mut().map(|m| &mut m.flood));
    if let Some(m) = memo.as_mut() {
        m.flood.remember_sets(set_of, table.sets.clone());
    }
    clock.lap("regions");
    let raw = if mesh.dim == 3 {
        let absorbed = absorb_fragments(&mesh, raw, &table.sets);
        clock.lap("sampling fragments");
        absorbed
    } else {
        raw
    };
    let (regions, region_of) = order_regions(&mesh, &table, raw);
    clock.lap("labels");
    let remembered = memo
        .as_deref_mut()
        .and_then(|m| m.portals(&mesh, &region_of, &regions));
    let (portals, face_portal, cycles) = match (remembered, memo.as_deref()) {
        (Some(found), Some(m)) => {
            let cycles = m.edge_cycles(&mesh, &region_of, &found);
            (found.portals, found.face_portal, Some(cycles))
        }
        _ => {
            let (portals, face_portal) = find_portals(&mesh, &region_of);
            (portals, face_portal, None)
        }
    };
    clock.lap("portals");
    let mut regions = regions;
    for p in &portals {
        for r in p.regions {
            regions[r.0 as usize].portals.push(p.id);
        }
    }
    mark_holes(&mut regions);
    let complex = match memo {
        Some(m) => {
            let cycles = cycles.unwrap_or_else(|| {
                let faces = portals.iter().flat_map(|p| p.faces.iter().copied());
                edge_cycles(&mesh, &region_of, &face_portal, &portals, faces)
            });
            let complex = RegionComplex::from_cycles(
                &portals,
                regions.len(),
                cycles.iter().map(|(_, c)| c.clone()),
            );
            m.remember(cycles, &mesh);
            complex
        }
        None => RegionComplex::build(&mesh, &region_of, &face_portal, &portals, regions.len()),
    };
    clock.lap("region complex");
    let obstacle_graph = ObstacleGraph::from_sets(
        obstacles.iter().map(|o| o.id).collect(),
        regions.iter().map(|r| r.label.obstacles.clone()),
    );
    clock.lap("obstacle graph");
    stats.phases.extend(clock.phases);
    JointCover {
        mesh,
        region_of,
        face_portal,
        regions,
        portals,
        complex,
        obstacle_graph,
        obstacles,
        resolution,
        bounds,
        free_measure,
        stats,
        walks: crate::walk::Walks::default(),
    }
}

/// The direction along which regions (and portals) sharing a key are ordered. Not an axis:
/// scenes are often symmetric about axis-parallel lines (the corners of a room, a box centred
/// in it), and two regions mirrored about such a line have centroids whose x (or y) coordinates
/// differ only by sampling noise, so ordering by x first would swap their indices when `h`
/// changes or an obstacle moves slightly. Along this generic direction mirrored regions are
/// far apart; ties are broken lexicographically.
const ORDER_DIRECTION: [f64; 3] = [1.0, 0.618_033_988_749_895, 0.381_966_011_250_105];

pub(crate) fn lex(a: &[f64; 3], b: &[f64; 3]) -> std::cmp::Ordering {
    let along = |p: &[f64; 3]| (0..3).map(|k| p[k] * ORDER_DIRECTION[k]).sum::<f64>();
    along(a)
        .total_cmp(&along(b))
        .then(a[0].total_cmp(&b[0]))
        .then(a[1].total_cmp(&b[1]))
        .then(a[2].total_cmp(&b[2]))
}

/// The order of regions: by adjacency set, then by centroid (see [`ORDER_DIRECTION`]).
pub(crate) fn region_order(
    a: (&[ObstacleId], &[f64; 3]),
    b: (&[ObstacleId], &[f64; 3]),
) -> std::cmp::Ordering {
    a.0.cmp(b.0).then(lex(a.1, b.1))
}

/// The order of portals: by region pair, then by centroid.
pub(crate) fn portal_order(a: &Portal, b: &Portal) -> std::cmp::Ordering {
    a.regions
        .cmp(&b.regions)
        .then(lex(&a.centroid, &b.centroid))
}

/// Measure and measure-weighted centroid of a set of cells (summed in the given order).
pub(crate) fn measure_and_centroid(mesh: &CellMesh, cells: &[u32]) -> (f64, [f64; 3]) {
    let mut measure = 0.0;
    let mut weighted = [0.0; 3];
    for &c in cells {
        let m = mesh.measure(c);
        let g = mesh.centroid(c);
        measure += m;
        for k in 0..3 {
            weighted[k] += m * g[k];
        }
    }
    let centroid = if measure > 0.0 {
        weighted.map(|x| x / measure)
    } else {
        mesh.centroid(cells[0])
    };
    (measure, centroid)
}

/// Orders regions by [`region_order`] and numbers them.
fn order_regions(
    mesh: &CellMesh,
    table: &SetTable,
    raw: Vec<RawRegion>,
) -> (Vec<Region>, Vec<u32>) {
    struct Summary {
        raw: RawRegion,
        measure: f64,
        centroid: [f64; 3],
    }
    let mut summaries: Vec<Summary> = raw
        .into_iter()
        .map(|r| {
            let (measure, centroid) = r
                .summary
                .unwrap_or_else(|| measure_and_centroid(mesh, &r.cells));
            Summary {
                raw: r,
                measure,
                centroid,
            }
        })
        .collect();
    summaries.sort_by(|a, b| {
        region_order(
            (&table.sets[a.raw.set as usize], &a.centroid),
            (&table.sets[b.raw.set as usize], &b.centroid),
        )
    });
    let mut region_of = vec![NONE; mesh.cells.len()];
    let mut regions = Vec::with_capacity(summaries.len());
    let mut index_in_set: BTreeMap<u32, u32> = BTreeMap::new();
    for (i, s) in summaries.into_iter().enumerate() {
        for &c in &s.raw.cells {
            region_of[c as usize] = i as u32;
        }
        let index = index_in_set.entry(s.raw.set).or_insert(0);
        let obstacles = table.sets[s.raw.set as usize].clone();
        regions.push(Region {
            id: RegionId(i as u32),
            label: RegionLabel {
                obstacles,
                index: *index,
            },
            measure: s.measure,
            centroid: s.centroid,
            cells: s.raw.cells.len(),
            contractible: s.raw.contractible,
            split: s.raw.split,
            absorbed: s.raw.absorbed,
            hole: None,
            portals: Vec::new(),
        });
        *index += 1;
    }
    (regions, region_of)
}

/// A region adjacent to one obstacle and to no other region lies in a cavity of that obstacle:
/// number such holes per obstacle (for the paper's hole labels).
fn mark_holes(regions: &mut [Region]) {
    let mut per_obstacle: BTreeMap<ObstacleId, u32> = BTreeMap::new();
    for r in regions.iter_mut() {
        if r.label.obstacles.len() == 1 && r.portals.is_empty() {
            let k = per_obstacle.entry(r.label.obstacles[0]).or_insert(0);
            *k += 1;
            r.hole = Some(*k);
        }
    }
}

/// [`mark_holes`] for the regions adjacent to `obstacle` alone, which are contiguous in label
/// order (for an update that changed some of them).
pub(crate) fn mark_holes_of(regions: &mut [Region], obstacle: ObstacleId) {
    let set = [obstacle];
    let range = set_range(regions, &set);
    let mut k = 0;
    for r in &mut regions[range] {
        r.hole = if r.portals.is_empty() {
            k += 1;
            Some(k)
        } else {
            None
        };
    }
}

/// The positions of the regions whose adjacency set is `set` (contiguous in label order).
pub(crate) fn set_range(regions: &[Region], set: &[ObstacleId]) -> std::ops::Range<usize> {
    let lo = regions.partition_point(|r| r.label.obstacles.as_slice() < set);
    let hi = lo + regions[lo..].partition_point(|r| r.label.obstacles.as_slice() == set);
    lo..hi
}

/// Portals: faces between cells of different regions, grouped by region pair and split into
/// connected components (faces sharing a vertex in 2D, an edge in 3D).
fn find_portals(mesh: &CellMesh, region_of: &[u32]) -> (Vec<Portal>, Vec<[u32; 4]>) {
    let arity = mesh.arity();
    // ((region a, region b), (cell on a's side, face index)), grouped by sorting.
    let mut all: Vec<((u32, u32), (u32, u8))> = Vec::new();
    for c in 0..mesh.cells.len() as u32 {
        let rc = region_of[c as usize];
        if rc == NONE {
            continue;
        }
        for k in 0..arity {
            let nb = mesh.neighbors[c as usize][k];
            if nb == NONE {
                continue;
            }
            let rn = region_of[nb as usize];
            if rn == NONE || rn == rc || rc > rn {
                continue;
            }
            all.push(((rc, rn), (c, k as u8)));
        }
    }
    all.sort_unstable();
    let mut portals: Vec<Portal> = Vec::new();
    for group in all.chunk_by(|x, y| x.0 == y.0) {
        let (a, b) = group[0].0;
        let faces: Vec<(u32, u8)> = group.iter().map(|x| x.1).collect();
        for component in face_components(mesh, &faces) {
            portals.push(make_portal(mesh, [a, b], component));
        }
    }
    portals.sort_by(portal_order);
    let mut face_portal = vec![[NONE; 4]; mesh.cells.len()];
    for (i, p) in portals.iter_mut().enumerate() {
        p.id = PortalId(i as u32);
        for &(c, k) in &p.faces {
            mesh.set_on_both_sides(&mut face_portal, c, k as usize, i as u32);
        }
    }
    (portals, face_portal)
}

/// The portal between regions `regions` (smaller first) made of `faces` (cells on the first
/// region's side), with its width and centroid (its id is set by the caller).
pub(crate) fn make_portal(mesh: &CellMesh, regions: [u32; 2], faces: Vec<(u32, u8)>) -> Portal {
    let mut width: f64 = 0.0;
    let mut weight = 0.0;
    let mut weighted = [0.0; 3];
    for &(c, k) in &faces {
        let (f, n) = mesh.face_array(c, k as usize);
        let pts: Vec<[f64; 3]> = f[..n].iter().map(|&v| mesh.points[v as usize]).collect();
        for i in 0..pts.len() {
            for j in i + 1..pts.len() {
                width = width.max(distance(&pts[i], &pts[j]));
            }
        }
        let m = face_measure(&pts);
        let g = mean(&pts);
        weight += m;
        for d in 0..3 {
            weighted[d] += m * g[d];
        }
    }
    let centroid = if weight > 0.0 {
        weighted.map(|x| x / weight)
    } else {
        let (c, k) = faces[0];
        let f = mesh.face(c, k as usize);
        mean(
            &f.iter()
                .map(|&v| mesh.points[v as usize])
                .collect::<Vec<_>>(),
        )
    };
    Portal {
        id: PortalId(0),
        regions: regions.map(RegionId),
        faces,
        width,
        centroid,
    }
}

/// Connected components of a set of faces (of free cells) in free space: two 3D faces are
/// connected when they share an edge inside free space ([`CellMesh::edge_is_free`]). An edge
/// on an obstacle surface or on the box does not join them: there the shared boundary is
/// pinched by the obstacle, and one portal on both sides of it would let a loop around the
/// obstacle cross it in and back out, cancelling (the 3D form of the 2D rule below).
pub(crate) fn face_components(mesh: &CellMesh, faces: &[(u32, u8)]) -> Vec<Vec<(u32, u8)>> {
    if mesh.dim == 2 {
        // Every 2D vertex is a boundary sample, on an obstacle: two edges meeting at a vertex
        // are separated there by that obstacle, so each edge is its own portal. (Joining them
        // made a loop around the obstacle cross one portal in and back out, which cancels.)
        return faces.iter().map(|&f| vec![f]).collect();
    }
    let n = faces.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    // Key: an edge (3D) -> the first face having it, if the edge is inside free space (its fan
    // is walked once, by the first face that has it).
    let mut first: BTreeMap<(u32, u32), Option<usize>> = BTreeMap::new();
    for (i, &(c, k)) in faces.iter().enumerate() {
        let (f, _) = mesh.face_array(c, k as usize);
        let keys = [
            (f[0].min(f[1]), f[0].max(f[1])),
            (f[1].min(f[2]), f[1].max(f[2])),
            (f[0].min(f[2]), f[0].max(f[2])),
        ];
        for key in keys {
            match first.get(&key) {
                Some(&Some(j)) => {
                    let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
                    if ri != rj {
                        parent[ri.max(rj)] = ri.min(rj);
                    }
                }
                Some(None) => {}
                None => {
                    let free = mesh.edge_is_free(c, key.0, key.1);
                    first.insert(key, free.then_some(i));
                }
            }
        }
    }
    let mut by_root: BTreeMap<usize, Vec<(u32, u8)>> = BTreeMap::new();
    for (i, &f) in faces.iter().enumerate() {
        let r = find(&mut parent, i);
        by_root.entry(r).or_default().push(f);
    }
    by_root.into_values().collect()
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn mean(pts: &[[f64; 3]]) -> [f64; 3] {
    let mut s = [0.0; 3];
    for p in pts {
        for k in 0..3 {
            s[k] += p[k];
        }
    }
    s.map(|x| x / pts.len().max(1) as f64)
}

/// Length (2 points) or area (3 points) of a face.
fn face_measure(pts: &[[f64; 3]]) -> f64 {
    if pts.len() == 2 {
        return distance(&pts[0], &pts[1]);
    }
    let u = [
        pts[1][0] - pts[0][0],
        pts[1][1] - pts[0][1],
        pts[1][2] - pts[0][2],
    ];
    let v = [
        pts[2][0] - pts[0][0],
        pts[2][1] - pts[0][1],
        pts[2][2] - pts[0][2],
    ];
    let cx = u[1] * v[2] - u[2] * v[1];
    let cy = u[2] * v[0] - u[0] * v[2];
    let cz = u[0] * v[1] - u[1] * v[0];
    0.5 * (cx * cx + cy * cy + cz * cz).sqrt()
}
