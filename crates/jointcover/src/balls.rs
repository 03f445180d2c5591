//! Which obstacles a free tetrahedron's empty circumscribed ball meets (3D).
//!
//! A Delaunay tetrahedron of the surface samples is witnessed by its circumscribed ball, which
//! holds no sample inside. Its centre is a Voronoi vertex of the samples and approximates a
//! point of the obstacles' medial axis; the obstacles that ball touches are the ones nearest
//! to that point, i.e. the obstacles the tetrahedron is adjacent to in the sense of the
//! paper's Algorithm `algorithm:joint-cover`.
//!
//! The ball's four vertices name most of them, but not always all: an empty ball of radius `R`
//! may cut into a surface between samples, by a cap narrower than the sample spacing, without
//! having a sample of that surface on its sphere. Two cases matter for the joint cover:
//!
//! * **Cospherical samples.** Symmetric sample grids (a room's corner, where three walls are
//!   sampled alike) put more than four samples on one empty sphere. The Delaunay cell there is
//!   a polytope; the triangulation splits it into tetrahedra by symbolic perturbation, and a
//!   tetrahedron of that split may miss one of the obstacles on the sphere. Its ball is the
//!   polytope's ball, which touches them all.
//! * **Nearly tied obstacles.** Where two obstacles are almost equally near a medial point, the
//!   ball touches the nearer one at samples and the other, between samples, only by a shallow
//!   cap; which of the two the tetrahedron's vertices happen to name depends on where the
//!   samples fall.
//!
//! So the adjacency set of a free tetrahedron is its vertices' owners plus every obstacle (or
//! wall) that its closed circumscribed ball meets. This makes the set a function of the ball,
//! independent of how ties among cospherical samples are broken, and it is the discrete
//! counterpart of "the obstacles nearest to this point of the medial axis".

use crate::mesh::CellKind;
use crate::scene::{ObstacleId, Spatial};

/// The centre and radius of the sphere through four points, `None` when they are (nearly)
/// coplanar.
pub(crate) fn circumsphere(p: &[[f64; 3]; 4]) -> Option<([f64; 3], f64)> {
    let a = p[0];
    let d: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|k| p[i + 1][k] - a[k]));
    let cross = |u: &[f64; 3], v: &[f64; 3]| {
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let dot = |u: &[f64; 3], v: &[f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let c12 = cross(&d[1], &d[2]);
    let c20 = cross(&d[2], &d[0]);
    let c01 = cross(&d[0], &d[1]);
    let det = dot(&d[0], &c12);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let (n0, n1, n2) = (dot(&d[0], &d[0]), dot(&d[1], &d[1]), dot(&d[2], &d[2]));
    let off: [f64; 3] =
        std::array::from_fn(|k| (n0 * c12[k] + n1 * c20[k] + n2 * c01[k]) / (2.0 * det));
    let r = dot(&off, &off).sqrt();
    let centre = [a[0] + off[0], a[1] + off[1], a[2] + off[2]];
    (r.is_finite() && centre.iter().all(|x| x.is_finite())).then_some((centre, r))
}

/// For each cell, the obstacles its closed circumscribed ball meets that are not among its
/// vertices' owners (sorted; empty for obstacle cells and flat cells), packed as offsets and
/// ids. `tol` absorbs rounding in the computed centre and radius.
pub(crate) fn ball_contacts(
    spatial: &Spatial,
    points: &[[f64; 3]],
    cells: &[[u32; 4]],
    kind: &[CellKind],
    owners: &[Vec<ObstacleId>],
    tol: f64,
) -> (Vec<u32>, Vec<ObstacleId>) {
    let diameter = spatial.bounds.diagonal();
    let mut start = Vec::with_capacity(cells.len() + 1);
    let mut ids = Vec::new();
    start.push(0u32);
    let mut found: Vec<ObstacleId> = Vec::new();
    for (c, v) in cells.iter().enumerate() {
        found.clear();
        if kind[c] == CellKind::Free {
            let p = v.map(|i| points[i as usize]);
            if let Some((centre, r)) = circumsphere(&p)
                && r <= diameter
            {
                let own = |o: ObstacleId| {
                    v.iter()
                        .any(|&i| owners.get(i as usize).is_some_and(|l| l.contains(&o)))
                };
                for o in balls_meeting(spatial, &centre, r + tol) {
                    if !own(o) {
                        found.push(o);
                    }
                }
            }
        }
        ids.extend_from_slice(&found);
        start.push(ids.len() as u32);
    }
    (start, ids)
}

/// The obstacles and walls within distance `r` of `centre`, sorted.
fn balls_meeting(spatial: &Spatial, centre: &[f64; 3], r: f64) -> Vec<ObstacleId> {
    let mut out: Vec<ObstacleId> = spatial
        .grid
        .near(centre, r)
        .into_iter()
        .filter(|&i| spatial.boxes[i as usize].distance_to_point(centre) <= r)
        .map(|i| ObstacleId(i + 1))
        .filter(|&o| spatial.distance(o, centre) <= r)
        .collect();
    for w in &spatial.walls {
        if w.distance(centre) <= r && !out.contains(&w.id) {
            out.push(w.id);
        }
    }
    out.sort_unstable();
    out
}

/// For each free cell, the obstacles owning vertices of the other cells of its Delaunay
/// polytope (the free cells reached across faces whose opposite vertex lies exactly on the
/// cell's circumsphere) that its own vertices do not name. Packed like [`ball_contacts`].
pub(crate) fn polytope_contacts(
    points: &[[f64; 3]],
    cells: &[[u32; 4]],
    neighbors: &[[u32; 4]],
    kind: &[CellKind],
    owners: &[Vec<ObstacleId>],
) -> (Vec<u32>, Vec<ObstacleId>) {
    use finer_triangulate::predicates::{insphere, orient3d};
    let n = cells.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            parent[x as usize] = parent[parent[x as usize] as usize];
            x = parent[x as usize];
        }
        x
    }
    let free = |c: usize| kind[c] == CellKind::Free;
    for c in 0..n {
        if !free(c) {
            continue;
        }
        let p = cells[c].map(|i| points[i as usize]);
        if orient3d(&p[0], &p[1], &p[2], &p[3]) == 0.0 {
            continue;
        }
        for k in 0..4 {
            let nb = neighbors[c][k];
            if nb == u32::MAX || (nb as usize) < c || !free(nb as usize) {
                continue;
            }
            let far = cells[nb as usize]
                .iter()
                .copied()
                .find(|v| !cells[c].contains(v));
            let Some(far) = far else { continue };
            if insphere(&p[0], &p[1], &p[2], &p[3], &points[far as usize]) == 0.0 {
                let (a, b) = (find(&mut parent, c as u32), find(&mut parent, nb));
                if a != b {
                    parent[a.max(b) as usize] = a.min(b);
                }
            }
        }
    }
    let mut union: std::collections::BTreeMap<u32, Vec<ObstacleId>> = Default::default();
    for c in 0..n {
        let r = find(&mut parent, c as u32);
        if r as usize != c || parent[c] != c as u32 {
            union.entry(r).or_default();
        }
    }
    for c in 0..n {
        let r = find(&mut parent, c as u32);
        if let Some(list) = union.get_mut(&r) {
            for &v in &cells[c] {
                list.extend(owners.get(v as usize).into_iter().flatten().copied());
            }
        }
    }
    for list in union.values_mut() {
        list.sort_unstable();
        list.dedup();
    }
    let mut start = Vec::with_capacity(n + 1);
    let mut ids = Vec::new();
    start.push(0u32);
    for c in 0..n {
        let r = find(&mut parent, c as u32);
        if free(c)
            && let Some(list) = union.get(&r)
        {
            for &o in list {
                let own = cells[c]
                    .iter()
                    .any(|&v| owners.get(v as usize).is_some_and(|l| l.contains(&o)));
                if !own {
                    ids.push(o);
                }
            }
        }
        start.push(ids.len() as u32);
    }
    (start, ids)
}
