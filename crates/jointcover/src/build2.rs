//! The 2D joint cover: sample the boundaries, triangulate with every boundary piece as a
//! constrained edge, mark the triangles inside obstacles, and hand the cell mesh to the region
//! builder.

use finer_triangulate::{Triangulation2, constrained_delaunay_2d};

use crate::CoverError;
use crate::cover::{JointCover, ObstacleInfo, Stats, assemble};
use crate::mesh::{CellKind, CellMesh, NONE};
use crate::sample2::{Interior, sample};
use crate::scene::{ObstacleId, Planar, Scene};

/// Most sample points a decomposition may use.
pub(crate) const MAX_SAMPLES: usize = 20_000_000;

/// Decomposes a 2D scene at resolution `h`.
pub(crate) fn decompose_planar(
    scene: &Scene,
    plane: &Planar,
    h: f64,
    started: std::time::Instant,
) -> Result<JointCover, CoverError> {
    let estimate = estimated_samples(plane, h);
    if estimate > MAX_SAMPLES as f64 {
        return Err(CoverError::ResolutionTooFine {
            resolution: h,
            points: estimate as usize,
        });
    }
    let mut clock = crate::cover::PhaseClock::start();
    let samples = sample(plane, scene.walls, h);
    clock.lap("sampling");
    let segments: Vec<[u32; 2]> = samples.segments.iter().map(|s| s.ends).collect();
    let cdt = constrained_delaunay_2d(&samples.points, &segments)?;
    clock.lap("triangulation");
    if let Some(c) = cdt.crossings().first() {
        // Obstacles are validated not to overlap, so boundary pieces never cross.
        return Err(CoverError::Internal(format!(
            "boundary pieces {} and {} cross",
            c.segments[0], c.segments[1]
        )));
    }
    let tri = cdt.triangulation();
    let n_cells = tri.triangles().len();
    let mut kind = vec![CellKind::Free; n_cells];
    let mut seeds: Vec<(u32, ObstacleId)> = Vec::new();
    for (i, seg) in samples.segments.iter().enumerate() {
        for w in cdt.pieces(i).windows(2) {
            for &(owner, side) in &seg.owners {
                let directed = match side {
                    Interior::Left => (w[0], w[1]),
                    Interior::Right => (w[1], w[0]),
                    Interior::Outside => continue,
                };
                if let Some(t) = triangle_left_of(tri, directed.0, directed.1) {
                    seeds.push((t, owner));
                }
            }
        }
    }
    // Flood each obstacle's interior from the triangles inside its boundary pieces, never
    // crossing a constrained edge.
    let mut stack = Vec::new();
    for (t, owner) in seeds {
        if kind[t as usize] != CellKind::Free {
            continue;
        }
        kind[t as usize] = CellKind::Obstacle(owner);
        stack.push(t);
        while let Some(t) = stack.pop() {
            for k in 0..3 {
                let nb = tri.neighbors()[t as usize][k];
                if nb == NONE || tri.is_constrained(t, k) || kind[nb as usize] != CellKind::Free {
                    continue;
                }
                kind[nb as usize] = CellKind::Obstacle(owner);
                stack.push(nb);
            }
        }
    }
    clock.lap("obstacle cells");
    let points: Vec<[f64; 3]> = tri.points().iter().map(|p| [p[0], p[1], 0.0]).collect();
    let mut owners: Vec<&[ObstacleId]> = samples.owners.iter().map(|o| o.as_slice()).collect();
    owners.resize(points.len(), &[]);
    let (owner_start, owner_ids) = CellMesh::pack_owners(&owners);
    let mesh = CellMesh {
        dim: 2,
        points,
        cells: tri
            .triangles()
            .iter()
            .map(|t| [t[0], t[1], t[2], NONE])
            .collect(),
        neighbors: tri
            .neighbors()
            .iter()
            .map(|n| [n[0], n[1], n[2], NONE])
            .collect(),
        kind,
        owner_start,
        owner_ids,
    };
    let mesh = crate::canonical::canonical_planar(mesh);
    clock.lap("canonical numbering");
    let obstacles = obstacle_infos(scene);
    let free = free_area(plane);
    let stats = Stats {
        seconds: 0.0,
        points: mesh.points.len(),
        simplices: mesh.cells.len(),
        refinement_rounds: 0,
        phases: clock.phases,
    };
    let bounds = (
        [plane.bounds.min[0], plane.bounds.min[1], 0.0],
        [plane.bounds.max[0], plane.bounds.max[1], 0.0],
    );
    let mut cover = assemble(mesh, obstacles, h, bounds, free, stats, None);
    cover.stats.seconds = started.elapsed().as_secs_f64();
    Ok(cover)
}

/// The obstacles and walls of a 2D scene's geometry, by id.
pub(crate) fn planar_obstacle_infos(plane: &Planar) -> Vec<ObstacleInfo> {
    infos(plane.obstacle_count(), |id| plane.name(id))
}

/// The obstacles and walls of a scene, by id.
pub(crate) fn obstacle_infos(scene: &Scene) -> Vec<ObstacleInfo> {
    infos(scene.obstacle_count(), |id| scene.name(id))
}

fn infos<'a>(count: usize, name: impl Fn(ObstacleId) -> Option<&'a str>) -> Vec<ObstacleInfo> {
    (1..=count as u32)
        .map(|i| ObstacleInfo {
            id: ObstacleId(i),
            name: name(ObstacleId(i)).unwrap_or("?").to_string(),
        })
        .collect()
}

/// A rough count of the samples resolution `h` needs: total boundary length over `h`.
fn estimated_samples(plane: &Planar, h: f64) -> f64 {
    let mut length = 0.0;
    for p in &plane.polygons {
        let n = p.vertices.len();
        for i in 0..n {
            let (a, b) = p.edge(i);
            length += ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        }
        length += n as f64 * h;
    }
    let [x0, y0] = plane.bounds.min;
    let [x1, y1] = plane.bounds.max;
    length += 2.0 * ((x1 - x0) + (y1 - y0));
    length / h
}

/// The box's area minus the obstacles' areas (shoelace formula).
pub(crate) fn free_area(plane: &Planar) -> f64 {
    let [x0, y0] = plane.bounds.min;
    let [x1, y1] = plane.bounds.max;
    let mut area = (x1 - x0) * (y1 - y0);
    for p in &plane.polygons {
        let n = p.vertices.len();
        let mut twice = 0.0;
        for i in 0..n {
            let (a, b) = p.edge(i);
            twice += a[0] * b[1] - a[1] * b[0];
        }
        area -= 0.5 * twice.abs();
    }
    area
}

/// The triangle having the directed edge `u → w` in counter-clockwise order (the triangle to
/// the left of the edge), found by turning around `u`.
pub(crate) fn triangle_left_of(tri: &Triangulation2, u: u32, w: u32) -> Option<u32> {
    let start = tri.vertex_triangle(u);
    if start == NONE {
        return None;
    }
    let at = |t: u32| {
        let v = tri.triangles()[t as usize];
        (0..3).find(|&k| v[k] == u).map(|k| (k, v))
    };
    // Turn counter-clockwise, then clockwise (a hull vertex's fan is open on one side).
    for direction in [0usize, 1] {
        let mut t = start;
        for _ in 0..tri.triangles().len() {
            let (k, v) = at(t)?;
            if v[(k + 1) % 3] == w {
                return Some(t);
            }
            // Counter-clockwise: across the edge (prev, u), opposite next(k); clockwise: across
            // (u, next), opposite prev(k).
            let across = if direction == 0 {
                (k + 1) % 3
            } else {
                (k + 2) % 3
            };
            let nb = tri.neighbors()[t as usize][across];
            if nb == NONE || nb == start {
                break;
            }
            t = nb;
        }
    }
    None
}
