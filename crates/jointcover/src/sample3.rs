//! Surface sampling of a 3D scene: points on every obstacle surface and wall no farther apart
//! than the resolution (along edges, and on a barycentric grid inside faces).
//!
//! Shared edges are sampled once, from a canonical direction, so both faces get bit-identical
//! points. Points on the box's faces are computed from the face's own coordinate, so they lie on
//! the wall exactly. Samples of touching obstacles (a platform against a pillar) lie on both
//! surfaces only up to rounding, so ownership of a computed point is decided by distance with a
//! tolerance of `1e-9` of the scene's diameter — it decides which obstacles a vertex belongs to,
//! never a geometric predicate.

use std::collections::HashMap;

use crate::scene::{ObstacleId, Spatial, WallsMode};

/// The sampled surfaces.
#[derive(Debug, Clone, Default)]
pub(crate) struct Samples3 {
    /// Distinct sample points.
    pub(crate) points: Vec<[f64; 3]>,
    /// For each point, the obstacles (walls included) whose boundary it lies on, sorted.
    pub(crate) owners: Vec<Vec<ObstacleId>>,
    /// For each obstacle mesh (index = id - 1), its feature edges: where two of its faces meet
    /// at an angle.
    pub(crate) feature_edges: Vec<Vec<[[f64; 3]; 2]>>,
    /// When kept ([`sample`]'s `keep`): each sampler's points, with the obstacle or wall whose
    /// sampler made it (`None` for the box's unowned clip points), in sampling order.
    pub(crate) origins: Vec<([f64; 3], Option<ObstacleId>)>,
    /// When kept: the edge crossings ([`touching_crossings`]), with their pair.
    pub(crate) crossings: Vec<([f64; 3], [ObstacleId; 2])>,
}

/// A point's coordinates as bits, `-0.0` counted as `0.0`: the identity of a sample.
pub(crate) fn key(p: &[f64; 3]) -> [u64; 3] {
    [
        (p[0] + 0.0).to_bits(),
        (p[1] + 0.0).to_bits(),
        (p[2] + 0.0).to_bits(),
    ]
}

struct Builder {
    out: Samples3,
    index: HashMap<[u64; 3], u32>,
    keep: bool,
}

impl Builder {
    fn add(&mut self, p: [f64; 3], owner: Option<ObstacleId>) {
        if self.keep {
            self.out.origins.push((p, owner));
        }
        self.insert(p, owner);
    }

    fn insert(&mut self, p: [f64; 3], owner: Option<ObstacleId>) {
        let next = self.out.points.len() as u32;
        let i = *self.index.entry(key(&p)).or_insert(next);
        if i == next {
            self.out.points.push(p);
            self.out.owners.push(Vec::new());
        }
        if let Some(o) = owner {
            let list = &mut self.out.owners[i as usize];
            if !list.contains(&o) {
                list.push(o);
            }
        }
    }
}

fn lerp(a: &[f64; 3], b: &[f64; 3], t: f64) -> [f64; 3] {
    [
        a[0] + t * (b[0] - a[0]),
        a[1] + t * (b[1] - a[1]),
        a[2] + t * (b[2] - a[2]),
    ]
}

fn length(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Relative size of the in-plane offsets of interior grid samples (see [`jittered`]).
const JITTER: f64 = 1e-3;

/// Divisions of a length for a grid that is offset by [`jittered`]: a little finer than `h`, so
/// that the offset samples are still no farther apart than `h`.
fn grid_divisions(len: f64, h: f64) -> usize {
    divisions(len, h / (1.0 + 2.0 * JITTER))
}

/// A deterministic pseudo-random number in `[-1, 1)` from a point's coordinates (SplitMix64 of
/// their bits), the same wherever the point is computed.
fn unit_hash(p: &[f64; 3], salt: u64) -> f64 {
    let mut z = salt;
    for x in p {
        z ^= (x + 0.0).to_bits();
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
    }
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Interior sample `x` of an axis-parallel rectangle, moved within the rectangle's plane along
/// its axes `u` and `v` by at most [`JITTER`] times the grid spacings `du`, `dv`. The coordinate
/// across the plane is untouched, so the sample stays exactly on the face. Regular grids put
/// many samples on common circles and spheres (every grid square, and facing grids on the floor
/// and the ceiling); the offsets make those configurations generic, so the triangulation's
/// floating-point filters decide its predicates instead of exact arithmetic and symbolic
/// perturbation (three times faster on a scene of 1,000 boxes). Walls keep their exact grids:
/// the floor's and the ceiling's grids face each other, and offsetting them made the thin
/// regions between floor and ceiling split differently at `h` and `h / 2` (bundled scene
/// `three-boxes-3d`), while on obstacle faces the offsets changed no label there.
fn jittered(mut x: [f64; 3], u: usize, du: f64, v: usize, dv: f64) -> [f64; 3] {
    let key = x;
    x[u] += JITTER * du * unit_hash(&key, 1);
    x[v] += JITTER * dv * unit_hash(&key, 2);
    x
}

fn divisions(len: f64, h: f64) -> usize {
    ((len / h).ceil() as usize).clamp(1, 1 << 16)
}

/// A rough count of the samples resolution `h` needs.
pub(crate) fn estimated_samples(spatial: &Spatial, h: f64) -> f64 {
    let mut area = 0.0;
    for m in &spatial.meshes {
        for t in 0..m.triangles.len() {
            let [a, b, c] = m.triangle(t);
            let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
            let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
            let n = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            area += 0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        }
        area += m.triangles.len() as f64 * h * h;
    }
    let e = [
        spatial.bounds.max[0] - spatial.bounds.min[0],
        spatial.bounds.max[1] - spatial.bounds.min[1],
        spatial.bounds.max[2] - spatial.bounds.min[2],
    ];
    area += 2.0 * (e[0] * e[1] + e[1] * e[2] + e[0] * e[2]);
    // Equilateral-grid density of a barycentric subdivision.
    2.0 * area / (h * h)
}

/// Numeric lexicographic order of points (the canonical direction of a shared edge).
fn before(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a[0].total_cmp(&b[0])
        .then(a[1].total_cmp(&b[1]))
        .then(a[2].total_cmp(&b[2]))
        .is_le()
}

/// Samples of segment `(p, q)` at `n` divisions, from the canonical end, end points included.
fn edge_points(p: &[f64; 3], q: &[f64; 3], n: usize) -> Vec<[f64; 3]> {
    let (a, b) = if before(p, q) { (p, q) } else { (q, p) };
    (0..=n)
        .map(|k| {
            if k == n {
                *b
            } else {
                lerp(a, b, k as f64 / n as f64)
            }
        })
        .collect()
}

/// A mesh's planar facets: maximal sets of edge-adjacent, exactly coplanar triangles.
fn facets(m: &crate::scene::Mesh) -> Vec<Vec<usize>> {
    use finer_triangulate::predicates::orient3d;
    let n = m.triangles.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    let mut by_edge: HashMap<(u32, u32), usize> = HashMap::new();
    for (t, tri) in m.triangles.iter().enumerate() {
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let e = (tri[i].min(tri[j]), tri[i].max(tri[j]));
            if let Some(&u) = by_edge.get(&e) {
                let other = m.triangles[u];
                let apex = other
                    .iter()
                    .copied()
                    .find(|&v| v != e.0 && v != e.1)
                    .unwrap_or(other[0]);
                let [a, b, c] = tri.map(|v| m.vertices[v as usize]);
                if orient3d(&a, &b, &c, &m.vertices[apex as usize]) == 0.0 {
                    let (ra, rb) = (find(&mut parent, t), find(&mut parent, u));
                    parent[ra.max(rb)] = ra.min(rb);
                }
            } else {
                by_edge.insert(e, t);
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for t in 0..n {
        let r = find(&mut parent, t);
        groups.entry(r).or_default().push(t);
    }
    groups.into_values().collect()
}

/// The corners of a facet of two triangles forming a rectangle, in order around it.
fn rectangle(m: &crate::scene::Mesh, facet: &[usize]) -> Option<[[f64; 3]; 4]> {
    if facet.len() != 2 {
        return None;
    }
    let (t, u) = (m.triangles[facet[0]], m.triangles[facet[1]]);
    let shared: Vec<u32> = t.iter().copied().filter(|v| u.contains(v)).collect();
    if shared.len() != 2 {
        return None;
    }
    let a = t.iter().copied().find(|v| !shared.contains(v))?;
    let c = u.iter().copied().find(|v| !shared.contains(v))?;
    let p = |i: u32| m.vertices[i as usize];
    let corners = [p(a), p(shared[0]), p(c), p(shared[1])];
    let dot = |o: usize, x: usize, y: usize| {
        let u: Vec<f64> = (0..3).map(|k| corners[x][k] - corners[o][k]).collect();
        let v: Vec<f64> = (0..3).map(|k| corners[y][k] - corners[o][k]).collect();
        u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
    };
    // Right angles at all four corners (exactly, as for boxes and vertical prism sides).
    let right = dot(0, 1, 3) == 0.0 && dot(2, 1, 3) == 0.0 && dot(1, 0, 2) == 0.0;
    right.then_some(corners)
}

/// Samples every obstacle surface and wall of `spatial` at spacing at most `h`, with feature
/// edges (where two faces of an obstacle meet at an angle) at spacing `h / 2`, and the edge
/// crossings of touching obstacles; records who made each point when `keep`.
pub(crate) fn sample(spatial: &Spatial, walls: WallsMode, h: f64, keep: bool) -> Samples3 {
    let mut b = Builder {
        out: Samples3::default(),
        index: HashMap::new(),
        keep,
    };
    for m in &spatial.meshes {
        let features = sample_mesh(m, h, |x| b.add(x, Some(m.id)));
        b.out.feature_edges.push(features);
    }
    sample_box(spatial, walls, h, |x, owner| b.add(x, owner));
    let mut crossings = Vec::new();
    touching_crossings(
        spatial,
        &b.out.feature_edges,
        |_| true,
        |x, pair| {
            crossings.push((x, pair));
        },
    );
    for &(x, [a, c]) in &crossings {
        b.insert(x, Some(a));
        b.insert(x, Some(c));
    }
    let mut out = b.out;
    if keep {
        out.crossings = crossings;
    }
    let tol = owner_tolerance(spatial);
    for (p, owners) in out.points.iter().zip(out.owners.iter_mut()) {
        complete_owners(spatial, p, owners, tol);
    }
    out
}

/// The crossings ([`edge_crossings`]) of every pair of touching obstacles `wanted` accepts,
/// with the pair, `features` being each obstacle mesh's feature edges (index = id - 1; walls
/// have none).
pub(crate) fn touching_crossings(
    spatial: &Spatial,
    features: &[Vec<[[f64; 3]; 2]>],
    mut wanted: impl FnMut([ObstacleId; 2]) -> bool,
    mut add: impl FnMut([f64; 3], [ObstacleId; 2]),
) {
    let tol = owner_tolerance(spatial);
    let of = |o: ObstacleId| (o.0 as usize).checked_sub(1).and_then(|i| features.get(i));
    for &pair in &spatial.touching {
        if let (Some(fa), Some(fc)) = (of(pair[0]), of(pair[1]))
            && wanted(pair)
        {
            edge_crossings(fa, fc, tol, |x| add(x, pair));
        }
    }
}

/// Where a feature edge of one obstacle crosses a feature edge of another that touches it
/// (two boxes resting on each other with crossing edges): a corner of their contact that is a
/// vertex of neither, sampled so refinement need not close in on it. `a` is the obstacle with
/// the smaller id; each crossing is the point on `a`'s edge, passed to `add` once per pair of
/// edges, in the order of the edge lists.
pub(crate) fn edge_crossings(
    a: &[[[f64; 3]; 2]],
    b: &[[[f64; 3]; 2]],
    tol: f64,
    mut add: impl FnMut([f64; 3]),
) {
    let sub = |p: &[f64; 3], q: &[f64; 3]| -> [f64; 3] { std::array::from_fn(|k| p[k] - q[k]) };
    let dot = |p: &[f64; 3], q: &[f64; 3]| (0..3).map(|k| p[k] * q[k]).sum::<f64>();
    for [p0, p1] in a {
        let d = sub(p1, p0);
        for [q0, q1] in b {
            let e = sub(q1, q0);
            let r = sub(p0, q0);
            let (dd, ee, de) = (dot(&d, &d), dot(&e, &e), dot(&d, &e));
            let denom = dd * ee - de * de;
            // Parallel edges share their overlap's ends with the obstacles' vertices.
            if denom <= 1e-12 * dd * ee {
                continue;
            }
            let (dr, er) = (dot(&d, &r), dot(&e, &r));
            let s = (de * er - ee * dr) / denom;
            let t = (dd * er - de * dr) / denom;
            let inside = |u: f64, len2: f64| {
                let margin = tol / len2.sqrt();
                u > margin && u < 1.0 - margin
            };
            if !inside(s, dd) || !inside(t, ee) {
                continue;
            }
            // Coordinates an edge holds fixed are taken exactly (boxes: the exact corner).
            let x: [f64; 3] = std::array::from_fn(|k| {
                if d[k] == 0.0 {
                    p0[k]
                } else if e[k] == 0.0 {
                    q0[k]
                } else {
                    p0[k] + s * d[k]
                }
            });
            let y: [f64; 3] = std::array::from_fn(|k| q0[k] + t * e[k]);
            if length(&x, &y) <= tol {
                add(x);
            }
        }
    }
}

/// Adds to `owners` (the obstacles whose sampler produced `p`) every obstacle whose boundary
/// passes within `tol` of `p`, and sorts them: a sample's owners in [`sample`].
pub(crate) fn complete_owners(
    spatial: &Spatial,
    p: &[f64; 3],
    owners: &mut Vec<ObstacleId>,
    tol: f64,
) {
    for o in spatial.boundaries_near(p, tol) {
        if !owners.contains(&o) {
            owners.push(o);
        }
    }
    owners.sort_unstable();
}

/// The tolerance [`sample`] decides ownership with: `1e-9` of the scene's diameter.
pub(crate) fn owner_tolerance(spatial: &Spatial) -> f64 {
    1e-9 * length(&spatial.bounds.min, &spatial.bounds.max)
}

/// Samples one obstacle's surface (as [`sample`] does), passing each point to `add`; returns
/// its feature edges.
pub(crate) fn sample_mesh(
    m: &crate::scene::Mesh,
    h: f64,
    mut add: impl FnMut([f64; 3]),
) -> Vec<[[f64; 3]; 2]> {
    let facet_list = facets(m);
    let mut facet_of = vec![0usize; m.triangles.len()];
    for (f, ts) in facet_list.iter().enumerate() {
        for &t in ts {
            facet_of[t] = f;
        }
    }
    // Edges: feature edges (between facets) finer, edges inside a facet at h.
    let mut edge_facets: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (t, tri) in m.triangles.iter().enumerate() {
        for (i, j) in [(0, 1), (1, 2), (2, 0)] {
            let e = (tri[i].min(tri[j]), tri[i].max(tri[j]));
            edge_facets.entry(e).or_default().push(facet_of[t]);
        }
    }
    let mut edges: Vec<((u32, u32), bool)> = edge_facets
        .into_iter()
        .map(|(e, fs)| (e, fs.iter().any(|&f| f != fs[0])))
        .collect();
    edges.sort_unstable();
    let mut features = Vec::new();
    for ((i, j), feature) in edges {
        let (p, q) = (m.vertices[i as usize], m.vertices[j as usize]);
        if feature {
            features.push([p, q]);
        }
        let spacing = if feature { 0.5 * h } else { h };
        for x in edge_points(&p, &q, divisions(length(&p, &q), spacing)) {
            add(x);
        }
    }
    for facet in &facet_list {
        if let Some(c) = rectangle(m, facet) {
            let nu = grid_divisions(length(&c[0], &c[1]), h);
            let nv = grid_divisions(length(&c[0], &c[3]), h);
            // Axis-parallel rectangles (boxes) get in-plane offsets; others keep the grid.
            let axis_of = |a: &[f64; 3], b: &[f64; 3]| {
                let moving: Vec<usize> = (0..3).filter(|&k| a[k] != b[k]).collect();
                (moving.len() == 1).then(|| moving[0])
            };
            let axes = axis_of(&c[0], &c[1]).zip(axis_of(&c[0], &c[3]));
            for i in 1..nu {
                for j in 1..nv {
                    let (s, t) = (i as f64 / nu as f64, j as f64 / nv as f64);
                    let mut x: [f64; 3] = std::array::from_fn(|k| {
                        c[0][k] + s * (c[1][k] - c[0][k]) + t * (c[3][k] - c[0][k])
                    });
                    if let Some((u, v)) = axes {
                        let du = length(&c[0], &c[1]) / nu as f64;
                        let dv = length(&c[0], &c[3]) / nv as f64;
                        x = jittered(x, u, du, v, dv);
                    }
                    add(x);
                }
            }
            continue;
        }
        for &t in facet {
            let [a, p, q] = m.triangle(t);
            let n = divisions(length(&a, &p), h)
                .max(divisions(length(&p, &q), h))
                .max(divisions(length(&q, &a), h));
            for i in 1..n {
                for j in 1..n - i {
                    let (s, t) = (i as f64 / n as f64, j as f64 / n as f64);
                    let x: [f64; 3] =
                        std::array::from_fn(|k| a[k] + s * (p[k] - a[k]) + t * (q[k] - a[k]));
                    add(x);
                }
            }
        }
    }
    features
}

/// Samples the box's faces (as [`sample`] does): walls with their ids, or (walls `"none"`)
/// unowned clip points so the cells cover the box.
pub(crate) fn sample_box(
    spatial: &Spatial,
    walls: WallsMode,
    h: f64,
    mut add: impl FnMut([f64; 3], Option<ObstacleId>),
) {
    let lo = spatial.bounds.min;
    let hi = spatial.bounds.max;
    // (min corner, max corner, normal axis, owner) of each box face.
    type Face = ([f64; 3], [f64; 3], usize, Option<ObstacleId>);
    let mut faces: Vec<Face> = Vec::new();
    if walls == WallsMode::None {
        for axis in 0..3 {
            for value in [lo[axis], hi[axis]] {
                let (mut fmin, mut fmax) = (lo, hi);
                fmin[axis] = value;
                fmax[axis] = value;
                faces.push((fmin, fmax, axis, None));
            }
        }
    } else {
        for w in &spatial.walls {
            faces.push((w.min, w.max, w.side.axis, Some(w.id)));
        }
    }
    for (fmin, fmax, axis, owner) in faces {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        let nu = divisions(fmax[u] - fmin[u], h);
        let nv = divisions(fmax[v] - fmin[v], h);
        for i in 0..=nu {
            for j in 0..=nv {
                let mut x = [0.0; 3];
                x[axis] = fmin[axis];
                x[u] = if i == nu {
                    fmax[u]
                } else {
                    fmin[u] + (fmax[u] - fmin[u]) * (i as f64 / nu as f64)
                };
                x[v] = if j == nv {
                    fmax[v]
                } else {
                    fmin[v] + (fmax[v] - fmin[v]) * (j as f64 / nv as f64)
                };
                add(x, owner);
            }
        }
    }
}

/// The owners of a point added during refinement, known to lie on `on`'s surface.
pub(crate) fn owners_of(spatial: &Spatial, p: &[f64; 3], on: ObstacleId) -> Vec<ObstacleId> {
    let mut owners = spatial.boundaries_near(p, owner_tolerance(spatial));
    if !owners.contains(&on) {
        owners.push(on);
    }
    owners.sort_unstable();
    owners
}

#[cfg(test)]
mod tests {
    use super::*;

    fn crossings(a: &[[[f64; 3]; 2]], b: &[[[f64; 3]; 2]]) -> Vec<[f64; 3]> {
        let mut out = Vec::new();
        edge_crossings(a, b, 1e-9, |x| out.push(x));
        out
    }

    #[test]
    fn crossing_edges_of_touching_boxes_meet_at_the_exact_corner() {
        // A platform's lower edge along y over a box's upper edge along x, both at z = 1.2.
        let platform = [[[2.35, 1.1, 1.2], [2.35, 2.1, 1.2]]];
        let below = [[[2.3, 1.7, 1.2], [3.7, 1.7, 1.2]]];
        assert_eq!(crossings(&platform, &below), vec![[2.35, 1.7, 1.2]]);
        assert_eq!(crossings(&below, &platform), vec![[2.35, 1.7, 1.2]]);
    }

    #[test]
    fn edges_that_do_not_cross_inside_both_give_nothing() {
        let a = [[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]];
        // Parallel (overlapping), skew, meeting at an end, and passing beyond the end.
        for b in [
            [[0.5, 0.0, 0.0], [2.0, 0.0, 0.0]],
            [[0.5, -1.0, 0.1], [0.5, 1.0, 0.1]],
            [[1.0, -1.0, 0.0], [1.0, 1.0, 0.0]],
            [[1.5, -1.0, 0.0], [1.5, 1.0, 0.0]],
        ] {
            assert!(crossings(&a, &[b]).is_empty(), "{b:?}");
        }
        // A slanted edge through the middle crosses.
        let x = crossings(&a, &[[[0.0, -1.0, 0.0], [1.0, 1.0, 0.0]]]);
        assert_eq!(x.len(), 1);
        assert!((x[0][0] - 0.5).abs() < 1e-15 && x[0][1] == 0.0 && x[0][2] == 0.0);
    }
}
