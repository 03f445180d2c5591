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
use crate::assembly_memo::AssemblyMemo;
use crate::build2::obstacle_infos;
use crate::cover::{JointCover, Stats, assemble};
use crate::mesh::{CellKind, CellMesh};
use crate::numbering::Numbering;
use crate::sample3::{estimated_samples, owners_of, sample};
use crate::scene::{Containment, ObstacleId, Scene, Spatial};

/// Most refinement rounds.
pub(crate) const MAX_ROUNDS: usize = 64;

/// Decomposes a 3D scene at resolution `h`.
pub(crate) fn decompose_spatial(
    scene: &Scene,
    spatial: &Spatial,
    h: f64,
    started: std::time::Instant,
) -> Result<JointCover, CoverError> {
    Ok(refine_spatial(scene, spatial, h, started, false)?.cover)
}

/// A 3D decomposition with what an incremental update needs: the refined tetrahedralization,
/// each vertex's owners, the samples' feature edges and the refinement's fixes by round.
pub(crate) struct Refined3 {
    pub(crate) cover: JointCover,
    /// The cover's points and cells as `mesh`'s vertices and tetrahedra (when kept).
    pub(crate) numbering: Option<Numbering>,
    /// The cover's flood, for the next one (filled when kept).
    pub(crate) memo: AssemblyMemo,
    pub(crate) mesh: DelaunayMesh3,
    pub(crate) owners: Vec<Vec<ObstacleId>>,
    pub(crate) features: Vec<Vec<[[f64; 3]; 2]>>,
    pub(crate) refinement: Refinement,
    /// Sampler of each sample point: (point, obstacle whose sampler produced it, `None` for the
    /// box's unowned clip points).
    pub(crate) sample_origins: Vec<([f64; 3], Option<ObstacleId>)>,
    /// Edge crossings of touching obstacles (`sample3::edge_crossings`), with the pair.
    pub(crate) crossing_origins: Vec<([f64; 3], [ObstacleId; 2])>,
}

/// Samples, tetrahedralizes, refines and assembles; keeps the refinement's fixes when `keep`.
pub(crate) fn refine_spatial(
    scene: &Scene,
    spatial: &Spatial,
    h: f64,
    started: std::time::Instant,
    keep: bool,
) -> Result<Refined3, CoverError> {
    let estimate = estimated_samples(spatial, h);
    if estimate > crate::build2::MAX_SAMPLES as f64 {
        return Err(CoverError::ResolutionTooFine {
            resolution: h,
            points: estimate as usize,
        });
    }
    let mut clock = crate::cover::PhaseClock::start();
    let samples = sample(spatial, scene.walls, h, keep);
    clock.lap("sampling");
    let features = samples.feature_edges;
    let sample_origins = samples.origins;
    let crossing_origins = samples.crossings;
    let mut owners = samples.owners;
    let mut mesh = DelaunayMesh3::new(&samples.points)?;
    clock.lap("triangulation");
    let refinement = conform(spatial, &features, &mut mesh, &mut owners, keep)?;
    if !refinement.finished {
        return Err(CoverError::RefinementIncomplete {
            rounds: refinement.rounds,
            resolution: h,
        });
    }
    clock.lap("conforming refinement");
    let (cell_mesh, numbering) = spatial_cells(spatial, &mesh, &owners, &mut clock, keep);
    let mut memo = keep.then(AssemblyMemo::default);
    let cover = assemble_spatial(
        scene,
        spatial,
        h,
        cell_mesh,
        refinement.rounds,
        clock,
        started,
        memo.as_mut(),
    );
    Ok(Refined3 {
        cover,
        numbering,
        memo: memo.unwrap_or_default(),
        mesh,
        owners,
        features,
        refinement,
        sample_origins,
        crossing_origins,
    })
}

/// What a tetrahedron with these corners is: free, or the obstacle its centroid is in.
pub(crate) fn cell_kind(spatial: &Spatial, corners: &[[f64; 3]; 4]) -> CellKind {
    // (A sliver's centroid can lie on a face, where the summation order decides.)
    let mut sorted = *corners;
    sorted.sort_by(coordinate_order);
    match spatial.obstacle_at(&centroid(&sorted)) {
        Some(id) => CellKind::Obstacle(id),
        None => CellKind::Free,
    }
}

/// The canonical cell mesh of a refined tetrahedralization, and (when `numbered`) the
/// correspondence of its points and cells with `mesh`'s vertices and tetrahedron ids.
pub(crate) fn spatial_cells(
    spatial: &Spatial,
    mesh: &DelaunayMesh3,
    owners: &[Vec<ObstacleId>],
    clock: &mut crate::cover::PhaseClock,
    numbered: bool,
) -> (CellMesh, Option<Numbering>) {
    let tri = mesh.to_triangulation();
    let points: Vec<[f64; 3]> = tri.points().to_vec();
    let cells: Vec<[u32; 4]> = tri.tetrahedra().to_vec();
    let kind: Vec<CellKind> = cells
        .par_iter()
        .map(|v| cell_kind(spatial, &v.map(|i| points[i as usize])))
        .collect();
    clock.lap("obstacle cells");
    let empty: &[ObstacleId] = &[];
    let lists: Vec<&[ObstacleId]> = (0..points.len())
        .map(|i| owners.get(i).map_or(empty, |l| l.as_slice()))
        .collect();
    let (owner_start, owner_ids) = CellMesh::pack_owners(&lists);
    let (cell_mesh, point_order, cell_order) = crate::canonical::canonical_spatial(CellMesh {
        dim: 3,
        points,
        cells,
        neighbors: tri.neighbors().to_vec(),
        kind,
        owner_start,
        owner_ids,
    });
    // (Cells of `tri` are `mesh`'s tetrahedra in increasing id order.)
    let numbering = numbered.then(|| {
        let ids: Vec<u32> = mesh.tetrahedra().map(|(t, _)| t).collect();
        let slot_of_cell = cell_order.iter().map(|&c| ids[c as usize]).collect();
        Numbering::from_parts(
            mesh.points().len(),
            mesh.id_bound() as usize,
            point_order,
            slot_of_cell,
        )
    });
    clock.lap("canonical numbering");
    (cell_mesh, numbering)
}

/// The cover of a canonical 3D cell mesh (see [`assemble`] for `memo`).
#[allow(clippy::too_many_arguments)]
pub(crate) fn assemble_spatial(
    scene: &Scene,
    spatial: &Spatial,
    h: f64,
    cell_mesh: CellMesh,
    rounds: usize,
    clock: crate::cover::PhaseClock,
    started: std::time::Instant,
    memo: Option<&mut AssemblyMemo>,
) -> JointCover {
    let stats = Stats {
        seconds: 0.0,
        points: cell_mesh.points.len(),
        simplices: cell_mesh.cells.len(),
        refinement_rounds: rounds,
        phases: clock.phases,
    };
    let free = free_volume(spatial);
    let bounds = (spatial.bounds.min, spatial.bounds.max);
    let mut cover = assemble(
        cell_mesh,
        obstacle_infos(scene),
        h,
        bounds,
        free,
        stats,
        memo,
    );
    cover.stats.seconds = started.elapsed().as_secs_f64();
    cover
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

/// If the tetrahedron does not conform, its fix: a surface point to insert, the obstacle it is
/// on, and the tetrahedron's circumscribed ball.
fn nonconforming(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    pts: &[[f64; 3]; 4],
    verts: &[u32; 4],
    owners: &[Vec<ObstacleId>],
) -> Option<Fix> {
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
                        return progressing_point(spatial, features, o, pts, &c, &probe);
                    }
                }
            }
            Some(a) => {
                if spatial.containment(a, &probe) == Containment::Outside && away(a, &probe) {
                    return progressing_point(spatial, features, a, pts, &c, &probe);
                }
            }
        }
    }
    None
}

/// The point [`refinement_point`] picks for a tetrahedron `pts` whose centroid `c` and `probe`
/// lie on opposite sides of obstacle `o`'s surface, if it is well inside the tetrahedron's
/// circumscribed ball; otherwise the point where the segment from `c` to `probe` crosses the
/// surface, which lies inside the tetrahedron. Either way inserting it removes the tetrahedron
/// (a point outside the ball would not: refinement then stopped with the tetrahedron still
/// straddling the surface, two stacked boxes sharing an edge at `h = 0.6`).
fn progressing_point(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    o: ObstacleId,
    pts: &[[f64; 3]; 4],
    c: &[f64; 3],
    probe: &[f64; 3],
) -> Option<Fix> {
    let ball = Ball::around(pts);
    if let Some(p) = refinement_point(spatial, features, o, probe)
        && ball.radius.is_finite()
        && dist(&p, &ball.center) < (1.0 - 1e-6) * ball.radius
    {
        return Some(Fix {
            ball,
            point: p,
            on: o,
        });
    }
    // Bisection on the segment, then onto the surface (a rounding error away at most).
    let inside_at = |x: &[f64; 3]| spatial.containment(o, x) == Containment::Inside;
    let c_inside = inside_at(c);
    let (mut a, mut b) = (*c, *probe);
    for _ in 0..64 {
        let m = mid(&a, &b);
        if m == a || m == b {
            break;
        }
        if inside_at(&m) == c_inside {
            a = m;
        } else {
            b = m;
        }
    }
    let crossing = spatial.closest_boundary_point(o, &mid(&a, &b))?;
    Some(Fix {
        ball,
        point: crossing,
        on: o,
    })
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

/// A ball that holds a tetrahedron's circumscribed ball (rounding allowed for): what an
/// incremental update tests against the region an edit changes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Ball {
    pub(crate) center: [f64; 3],
    pub(crate) radius: f64,
}

impl Ball {
    /// The circumscribed ball of `p`, enlarged by a rounding margin; infinite when `p` is
    /// (nearly) flat.
    pub(crate) fn around(p: &[[f64; 3]; 4]) -> Ball {
        let d: [[f64; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|k| p[i + 1][k] - p[0][k]));
        let n2: [f64; 3] = std::array::from_fn(|i| d[i].iter().map(|x| x * x).sum());
        let cross = |a: &[f64; 3], b: &[f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let c12 = cross(&d[1], &d[2]);
        let c20 = cross(&d[2], &d[0]);
        let c01 = cross(&d[0], &d[1]);
        let det = d[0][0] * c12[0] + d[0][1] * c12[1] + d[0][2] * c12[2];
        let off: [f64; 3] = std::array::from_fn(|k| {
            (n2[0] * c12[k] + n2[1] * c20[k] + n2[2] * c01[k]) / (2.0 * det)
        });
        let center: [f64; 3] = std::array::from_fn(|k| p[0][k] + off[k]);
        let radius = p.iter().map(|q| dist(q, &center)).fold(0.0f64, f64::max);
        let scale = p.iter().flatten().map(|x| x.abs()).fold(radius, f64::max);
        if !radius.is_finite() || !center.iter().all(|x| x.is_finite()) {
            return Ball {
                center: p[0],
                radius: f64::INFINITY,
            };
        }
        Ball {
            center,
            radius: radius * (1.0 + 1e-9) + 1e-12 * scale,
        }
    }

    /// Whether the ball meets the box `lo..hi`.
    pub(crate) fn meets(&self, lo: &[f64; 3], hi: &[f64; 3]) -> bool {
        let mut d2 = 0.0;
        for k in 0..3 {
            let e = (lo[k] - self.center[k])
                .max(self.center[k] - hi[k])
                .max(0.0);
            d2 += e * e;
        }
        d2.sqrt() <= self.radius
    }

    /// Whether the ball lies inside the box `lo..hi`.
    pub(crate) fn inside(&self, lo: &[f64; 3], hi: &[f64; 3]) -> bool {
        (0..3).all(|k| self.center[k] - self.radius > lo[k] && self.center[k] + self.radius < hi[k])
    }
}

/// A surface point one non-conforming tetrahedron asked for.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Fix {
    /// The tetrahedron's ball.
    pub(crate) ball: Ball,
    /// The point to insert.
    pub(crate) point: [f64; 3],
    /// The obstacle it lies on.
    pub(crate) on: ObstacleId,
}

/// What conforming refinement did.
#[derive(Debug, Clone, Default)]
pub(crate) struct Refinement {
    /// Rounds that inserted points.
    pub(crate) rounds: usize,
    /// Round of each vertex (0 for samples, `r + 1` for points the fixes of round `r` added),
    /// with the obstacle a refinement point lies on (`None` for samples).
    pub(crate) round_of: Vec<(u32, Option<ObstacleId>)>,
    /// The fixes of each round (kept only when asked for).
    pub(crate) fixes: Vec<Vec<Fix>>,
    /// Whether it ended with every tetrahedron conforming (not by running out of rounds).
    pub(crate) finished: bool,
}

/// Points by x, then y, then z, as a total order (`-0.0` before `0.0`, unlike
/// `finer_triangulate::predicates::lex_cmp`), so a sort by it never depends on the input order.
pub(crate) fn coordinate_order(a: &[f64; 3], b: &[f64; 3]) -> std::cmp::Ordering {
    a[0].total_cmp(&b[0])
        .then(a[1].total_cmp(&b[1]))
        .then(a[2].total_cmp(&b[2]))
}

/// Tetrahedron `v`'s vertices in [`coordinate_order`]: what is computed from its corners in that
/// order (centroid, probes, ball) depends on its four points only, not on a numbering.
fn in_coordinate_order(points: &[[f64; 3]], mut v: [u32; 4]) -> [u32; 4] {
    v.sort_by(|&a, &b| coordinate_order(&points[a as usize], &points[b as usize]));
    v
}

/// The fixes `tets` ask for (each a live tetrahedron of `mesh` by id).
pub(crate) fn fixes_of(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    points: &[[f64; 3]],
    owners: &[Vec<ObstacleId>],
    tets: &[[u32; 4]],
) -> Vec<Fix> {
    tets.par_iter()
        .filter_map(|&v| {
            let v = in_coordinate_order(points, v);
            let pts = v.map(|i| points[i as usize]);
            nonconforming(spatial, features, &pts, &v, owners)
        })
        .collect()
}

/// The distinct points of `fixes` in a fixed order (lexicographic), each with the smallest
/// obstacle any fix puts it on: what a round inserts, whatever order the fixes were found in.
pub(crate) fn round_points(fixes: &[Fix]) -> Vec<([f64; 3], ObstacleId)> {
    let mut points: Vec<([f64; 3], ObstacleId)> = fixes.iter().map(|f| (f.point, f.on)).collect();
    points.sort_by(|a, b| coordinate_order(&a.0, &b.0).then(a.1.cmp(&b.1)));
    points.dedup_by(|a, b| a.0 == b.0);
    points
}

/// Conforming refinement in rounds: round `r` checks the tetrahedra that are new since round
/// `r - 1` (all of them in round 0) and inserts every point they ask for that is not yet a
/// vertex. A tetrahedron that survives a round asks for the same point again, which is then a
/// vertex, so round `r` inserts exactly the new points the whole of `DT(P_r)` asks for: the
/// final point set is a function of the samples, whatever order anything is found in.
fn conform(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    mesh: &mut DelaunayMesh3,
    owners: &mut Vec<Vec<ObstacleId>>,
    keep: bool,
) -> Result<Refinement, CoverError> {
    let mut out = Refinement {
        round_of: vec![(0, None); mesh.points().len()],
        ..Refinement::default()
    };
    let mut to_check: Vec<[u32; 4]> = mesh.tetrahedra().map(|(_, v)| v).collect();
    let mut stopped = false;
    for round in 0..MAX_ROUNDS {
        let fixes = fixes_of(spatial, features, mesh.points(), owners, &to_check);
        let points = round_points(&fixes);
        let asked = !fixes.is_empty();
        if keep {
            out.fixes.push(fixes);
        }
        let mut created = Vec::new();
        for (p, on) in points {
            if let Insertion3::Vertex(v) = mesh.insert(p)? {
                owners.push(owners_of(spatial, &p, on));
                debug_assert_eq!(v as usize, out.round_of.len());
                out.round_of.push((round as u32 + 1, Some(on)));
                created.extend(mesh.created());
            }
        }
        if created.is_empty() {
            // Fixes whose points are all vertices already would leave their tetrahedra in
            // place: a stall, not the end (progressing_point makes it not happen).
            out.finished = !asked;
            stopped = true;
            break;
        }
        out.rounds = round + 1;
        created.sort_unstable();
        created.dedup();
        to_check = created
            .into_iter()
            .filter_map(|t| mesh.tetrahedron(t))
            .collect();
    }
    if !stopped {
        // Out of rounds: finished only if the last round's tetrahedra ask for nothing.
        out.finished = fixes_of(spatial, features, mesh.points(), owners, &to_check).is_empty();
    }
    Ok(out)
}
