//! The 3D joint cover: sample the surfaces, tetrahedralize, refine until the tetrahedra conform
//! to the obstacles, mark the tetrahedra inside obstacles, and hand the cell mesh to the region
//! builder.
//!
//! Conforming refinement: a tetrahedron is marked by where its centroid is. It *conforms* when
//! its edge midpoints, face centroids and centroid all agree with that mark — none inside an
//! obstacle for a free tetrahedron, none outside for an obstacle's. For each one that does not,
//! the surface point of the offending obstacle nearest the disagreeing point is inserted, and
//! the check repeats on the new tetrahedra, until every tetrahedron conforms (or the round limit
//! is reached, which the statistics report).

use finer_triangulate::{DelaunayMesh3, Insertion3};
use rayon::prelude::*;
use smallvec::SmallVec;

use crate::CoverError;
use crate::build2::obstacle_infos;
use crate::cover::{JointCover, Stats, assemble};
use crate::mesh::{CellKind, CellMesh};
use crate::sample3::{estimated_samples, owners_of, sample};
use crate::scene::{Containment, ObstacleId, Scene, Spatial};

/// Most refinement rounds.
const MAX_ROUNDS: usize = 24;

/// Decomposes a 3D scene at resolution `h`.
pub(crate) fn decompose_spatial(
    scene: &Scene,
    spatial: &Spatial,
    h: f64,
    started: std::time::Instant,
) -> Result<JointCover, CoverError> {
    let estimate = estimated_samples(spatial, h);
    if estimate > crate::build2::MAX_SAMPLES as f64 {
        return Err(CoverError::ResolutionTooFine {
            resolution: h,
            points: estimate as usize,
        });
    }
    let mut clock = crate::cover::PhaseClock::start();
    let samples = sample(spatial, scene.walls, h);
    clock.lap("sampling");
    let features = samples.feature_edges;
    let mut owners = samples.owners;
    let mut mesh = DelaunayMesh3::new(&samples.points)?;
    clock.lap("triangulation");
    let all: Vec<u32> = mesh.tetrahedra().map(|(t, _)| t).collect();
    let rounds = conform(spatial, &features, &mut mesh, &mut owners, all)?;
    clock.lap("conforming refinement");
    let tri = mesh.to_triangulation();
    let points: Vec<[f64; 3]> = tri.points().to_vec();
    owners.resize(points.len(), Vec::new());
    let cells: Vec<[u32; 4]> = tri.tetrahedra().to_vec();
    let kind: Vec<CellKind> = cells
        .par_iter()
        .map(|v| {
            let c = centroid(&v.map(|i| points[i as usize]));
            match spatial.obstacle_at(&c) {
                Some(id) => CellKind::Obstacle(id),
                None => CellKind::Free,
            }
        })
        .collect();
    clock.lap("obstacle cells");
    let (owner_start, owner_ids) = CellMesh::pack_owners(&owners);
    let cell_mesh = CellMesh {
        dim: 3,
        points,
        cells,
        neighbors: tri.neighbors().to_vec(),
        kind,
        owner_start,
        owner_ids,
    };
    let stats = Stats {
        seconds: 0.0,
        points: cell_mesh.points.len(),
        simplices: cell_mesh.cells.len(),
        refinement_rounds: rounds,
        phases: clock.phases,
    };
    let free = free_volume(spatial);
    let bounds = (spatial.bounds.min, spatial.bounds.max);
    let mut cover = assemble(cell_mesh, obstacle_infos(scene), h, bounds, free, stats);
    cover.stats.seconds = started.elapsed().as_secs_f64();
    Ok(cover)
}

fn centroid(p: &[[f64; 3]]) -> [f64; 3] {
    let mut s = [0.0; 3];
    for q in p {
        for k in 0..3 {
            s[k] += q[k];
        }
    }
    s.map(|x| x / p.len() as f64)
}

fn mid(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [
        0.5 * (a[0] + b[0]),
        0.5 * (a[1] + b[1]),
        0.5 * (a[2] + b[2]),
    ]
}

/// If the tetrahedron does not conform, a surface point to insert and the obstacle it is on.
fn nonconforming(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    pts: &[[f64; 3]; 4],
    verts: &[u32; 4],
    owners: &[Vec<ObstacleId>],
) -> Option<([f64; 3], ObstacleId)> {
    let c = centroid(pts);
    let mark = spatial.obstacle_at(&c);
    // Obstacles that could cut the tetrahedron: those its vertices lie on, and its own.
    let mut candidates: SmallVec<[ObstacleId; 8]> = verts
        .iter()
        .flat_map(|&v| owners.get(v as usize).into_iter().flatten().copied())
        .filter(|&o| spatial.mesh(o).is_some())
        .collect();
    candidates.extend(mark);
    candidates.sort_unstable();
    candidates.dedup();
    if candidates.is_empty() {
        return None;
    }
    let mut probes = [[0.0; 3]; 10];
    let mut n = 0;
    for i in 0..4 {
        for j in i + 1..4 {
            probes[n] = mid(&pts[i], &pts[j]);
            n += 1;
        }
    }
    for skip in 0..4 {
        let face: [[f64; 3]; 3] = std::array::from_fn(|k| pts[if k < skip { k } else { k + 1 }]);
        probes[n] = centroid(&face);
        n += 1;
    }
    // Probes are rounded: one on a surface may land a rounding error off it, so a probe only
    // disagrees when it is clearly away from the surface.
    let tol = 1e-9 * spatial.bounds.diagonal();
    let away = |o: ObstacleId, p: &[f64; 3]| spatial.boundary_distance(o, p) > tol;
    for probe in probes {
        match mark {
            None => {
                for &o in &candidates {
                    if spatial.containment(o, &probe) == Containment::Inside && away(o, &probe) {
                        return refinement_point(spatial, features, o, &probe).map(|p| (p, o));
                    }
                }
            }
            Some(a) => {
                if spatial.containment(a, &probe) == Containment::Outside && away(a, &probe) {
                    return refinement_point(spatial, features, a, &probe).map(|p| (p, a));
                }
            }
        }
    }
    None
}

/// Where to add a sample so that the tetrahedra near `probe` conform to obstacle `o`: the
/// nearest point of `o`'s feature edges if it is about as near as the surface (a chord across a
/// convex edge is cured by sampling the edge, not the faces beside it), else the nearest point
/// of the surface.
fn refinement_point(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    o: ObstacleId,
    probe: &[f64; 3],
) -> Option<[f64; 3]> {
    let on_surface = spatial.closest_boundary_point(o, probe)?;
    let d_surface = dist(probe, &on_surface);
    let mut best: Option<([f64; 3], f64)> = None;
    for [a, b] in features.get(o.0 as usize - 1).into_iter().flatten() {
        let q = closest_on_segment(probe, a, b);
        let d = dist(probe, &q);
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((q, d));
        }
    }
    match best {
        Some((q, d)) if d <= 2.0 * d_surface => Some(q),
        _ => Some(on_surface),
    }
}

fn dist(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn closest_on_segment(p: &[f64; 3], a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    let ab = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let ap = [p[0] - a[0], p[1] - a[1], p[2] - a[2]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    if len2 == 0.0 {
        return *a;
    }
    let t = ((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / len2).clamp(0.0, 1.0);
    [a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]]
}

/// The box's volume minus the obstacles' volumes (divergence theorem on the outward meshes).
fn free_volume(spatial: &Spatial) -> f64 {
    let lo = spatial.bounds.min;
    let hi = spatial.bounds.max;
    let mut v = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    for m in &spatial.meshes {
        let mut six = 0.0;
        for t in 0..m.triangles.len() {
            let [a, b, c] = m.triangle(t);
            six += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
                + a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
        v -= six / 6.0;
    }
    v
}

/// Conforming refinement from the tetrahedra `to_check`; returns the number of rounds.
fn conform(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    mesh: &mut DelaunayMesh3,
    owners: &mut Vec<Vec<ObstacleId>>,
    mut to_check: Vec<u32>,
) -> Result<usize, CoverError> {
    let mut rounds = 0;
    while !to_check.is_empty() && rounds < MAX_ROUNDS {
        // Read-only checks, in parallel; the fixes are sorted below, so the result does not
        // depend on the order they are found in.
        let shared: &DelaunayMesh3 = mesh;
        let shared_owners: &[Vec<ObstacleId>] = owners;
        let mut fixes: Vec<([f64; 3], ObstacleId)> = to_check
            .par_iter()
            .filter_map(|&t| {
                let v = shared.tetrahedron(t)?;
                let pts = v.map(|i| shared.points()[i as usize]);
                nonconforming(spatial, features, &pts, &v, shared_owners)
            })
            .collect();
        if fixes.is_empty() {
            break;
        }
        rounds += 1;
        fixes.sort_by(|a, b| {
            a.0[0]
                .total_cmp(&b.0[0])
                .then(a.0[1].total_cmp(&b.0[1]))
                .then(a.0[2].total_cmp(&b.0[2]))
        });
        fixes.dedup_by(|a, b| a.0 == b.0);
        let mut created = Vec::new();
        let mut inserted = 0usize;
        for (p, on) in fixes {
            if let Insertion3::Vertex(_) = mesh.insert(p)? {
                owners.push(owners_of(spatial, &p, on));
                inserted += 1;
                created.extend(mesh.created());
            }
        }
        if inserted == 0 {
            break;
        }
        created.sort_unstable();
        created.dedup();
        to_check = created;
    }
    Ok(rounds)
}
