//! Exact 3D mesh geometry: point in closed mesh, triangle–triangle contact, mesh validity
//! (closed, manifold, consistently and outwardly oriented, not self-intersecting) and the overlap
//! relation between two meshes. Decisions use the exact [`orient3d`] sign.
//!
//! The overlap test rests on one fact: the interiors of two solids intersect iff the boundary of
//! one meets the interior of the other, or they are the same solid. Transversal face crossings,
//! same-facing coplanar face overlaps and vertices strictly inside the other solid are decided
//! exactly; edges and faces whose corners all lie on the other's boundary are decided by testing
//! their midpoint or centroid with exact rational arithmetic.

use std::collections::BTreeMap;

use finer_triangulate::exact::{exact_area2, exact_volume6};
use finer_triangulate::predicates::{orient2d, orient3d, sign};
use num_rational::BigRational;
use num_traits::{Signed, Zero};

use super::poly2::{self, P2};
use super::sweep::{Aabb, sweep_between, sweep_pairs};
use super::{Containment, PairRelation, ProblemKind};

/// A point in space.
pub type P3 = [f64; 3];

/// Exact sign of `orient3d(a, b, c, d)` (positive when `det[b-a, c-a, d-a] > 0`).
#[inline]
pub fn orient3(a: &P3, b: &P3, c: &P3, d: &P3) -> i8 {
    sign(orient3d(a, b, c, d))
}

/// Drops coordinate `axis` keeping a right-handed order, so that the projected orientation of a
/// triangle has the sign of its normal's `axis` component.
#[inline]
pub fn project(p: &P3, axis: usize) -> P2 {
    match axis {
        0 => [p[1], p[2]],
        1 => [p[2], p[0]],
        _ => [p[0], p[1]],
    }
}

/// The axis along which triangle `abc` has its largest projection, and the exact sign of that
/// projection's orientation (0 only for a degenerate triangle).
pub fn dominant_axis(a: &P3, b: &P3, c: &P3) -> (usize, i8) {
    let mut best = (2, 0i8, 0.0f64);
    for axis in 0..3 {
        let v = orient2d(&project(a, axis), &project(b, axis), &project(c, axis));
        if v.abs() > best.2 || (best.1 == 0 && v != 0.0) {
            best = (axis, sign(v), v.abs());
        }
    }
    (best.0, best.1)
}

/// Whether `abc` has zero area (collinear or repeated corners). Exact.
pub fn degenerate(a: &P3, b: &P3, c: &P3) -> bool {
    dominant_axis(a, b, c).1 == 0
}

/// A query point for the exact point-in-mesh test: a float point, or the exact (rational)
/// average of a few float points (an edge midpoint or a triangle centroid).
#[derive(Debug, Clone, Copy)]
pub enum QueryPoint<'a> {
    /// A point given in floating point.
    At(P3),
    /// The exact average of these points.
    Mean(&'a [P3]),
}

fn sign_of(r: &BigRational) -> i8 {
    if r.is_positive() {
        1
    } else if r.is_negative() {
        -1
    } else {
        0
    }
}

impl QueryPoint<'_> {
    /// A float approximation (exact for `At`).
    pub fn approx(&self) -> P3 {
        match self {
            QueryPoint::At(p) => *p,
            QueryPoint::Mean(ps) => {
                let n = ps.len() as f64;
                let mut m = [0.0; 3];
                for p in ps.iter() {
                    for k in 0..3 {
                        m[k] += p[k] / n;
                    }
                }
                m
            }
        }
    }

    /// Exact sign of `orient3d(a, b, c, self)`; orient3d is affine in each argument.
    fn orient_last(&self, a: &P3, b: &P3, c: &P3) -> i8 {
        match self {
            QueryPoint::At(p) => orient3(a, b, c, p),
            QueryPoint::Mean(ps) => {
                let mut s = BigRational::zero();
                for p in ps.iter() {
                    s += exact_volume6(a, b, c, p);
                }
                sign_of(&s)
            }
        }
    }

    /// Exact sign of `orient3d(self, q, a, b)`.
    fn orient_first(&self, q: &P3, a: &P3, b: &P3) -> i8 {
        match self {
            QueryPoint::At(p) => orient3(p, q, a, b),
            QueryPoint::Mean(ps) => {
                let mut s = BigRational::zero();
                for p in ps.iter() {
                    s += exact_volume6(p, q, a, b);
                }
                sign_of(&s)
            }
        }
    }

    /// Exact sign of `orient2d(a, b, project(self, axis))`.
    fn orient2_last(&self, a: &P2, b: &P2, axis: usize) -> i8 {
        match self {
            QueryPoint::At(p) => poly2::orient(a, b, &project(p, axis)),
            QueryPoint::Mean(ps) => {
                let mut s = BigRational::zero();
                for p in ps.iter() {
                    s += exact_area2(a, b, &project(p, axis));
                }
                sign_of(&s)
            }
        }
    }

    fn on_triangle(&self, a: &P3, b: &P3, c: &P3) -> bool {
        if self.orient_last(a, b, c) != 0 {
            return false;
        }
        let (axis, s) = dominant_axis(a, b, c);
        let (pa, pb, pc) = (project(a, axis), project(b, axis), project(c, axis));
        let o1 = self.orient2_last(&pa, &pb, axis) * s;
        let o2 = self.orient2_last(&pb, &pc, axis) * s;
        let o3 = self.orient2_last(&pc, &pa, axis) * s;
        o1 >= 0 && o2 >= 0 && o3 >= 0
    }
}

/// Ray directions tried in turn by [`point_in_mesh`]; a direction is abandoned when the ray
/// meets an edge or vertex exactly. Random unit vectors (fixed) keep exact hits rare.
const DIRECTIONS: [P3; 8] = [
    [-0.79054048, -0.16506441, 0.58974528],
    [0.22683540, 0.95210028, -0.20506282],
    [-0.90681998, -0.19929977, -0.37142581],
    [-0.56599511, 0.63539479, 0.52528373],
    [0.87825674, 0.18650994, -0.44031710],
    [-0.68878948, 0.70676557, 0.16140474],
    [-0.52746519, 0.63258780, 0.56710947],
    [0.22203769, 0.13848005, 0.96515415],
];

/// Exact point-in-mesh for a closed, non-self-intersecting triangle mesh (any orientation):
/// `Boundary` when the point lies on a triangle, else the parity of a ray's crossings.
pub fn point_in_mesh(
    verts: &[P3],
    tris: &[[u32; 3]],
    tri_boxes: &[Aabb<3>],
    bbox: &Aabb<3>,
    p: QueryPoint<'_>,
) -> Containment {
    let approx = p.approx();
    let exact = matches!(p, QueryPoint::At(_));
    let slack = if exact {
        0.0
    } else {
        1e-9 * (bbox.diagonal() + approx.iter().map(|x| x.abs()).sum::<f64>())
    };
    let near = |b: &Aabb<3>| {
        (0..3).all(|k| b.min[k] - slack <= approx[k] && approx[k] <= b.max[k] + slack)
    };
    if !near(bbox) {
        return Containment::Outside;
    }
    let corner = |t: &[u32; 3]| {
        (
            &verts[t[0] as usize],
            &verts[t[1] as usize],
            &verts[t[2] as usize],
        )
    };
    for (t, b) in tris.iter().zip(tri_boxes) {
        if near(b) {
            let (a, b2, c) = corner(t);
            if p.on_triangle(a, b2, c) {
                return Containment::Boundary;
            }
        }
    }
    let reach = 4.0 * (bbox.diagonal() + bbox.distance_to_point(&approx) + 1.0);
    'directions: for d in DIRECTIONS {
        let q = [
            approx[0] + d[0] * reach,
            approx[1] + d[1] * reach,
            approx[2] + d[2] * reach,
        ];
        let ray_box = Aabb::of_points([&approx, &q]);
        let mut crossings = 0usize;
        for (t, b) in tris.iter().zip(tri_boxes) {
            if !ray_box.intersects(b) && slack == 0.0 {
                continue;
            }
            let (a, b2, c) = corner(t);
            let s1 = p.orient_last(a, b2, c);
            let s2 = orient3(a, b2, c, &q);
            if s2 == 0 {
                continue 'directions;
            }
            if s1 == s2 || s1 == 0 {
                // Same side, or p on the plane but (checked above) not on the triangle: the
                // segment meets the plane at p only.
                continue;
            }
            let t1 = p.orient_first(&q, a, b2);
            let t2 = p.orient_first(&q, b2, c);
            let t3 = p.orient_first(&q, c, a);
            let has_pos = t1 > 0 || t2 > 0 || t3 > 0;
            let has_neg = t1 < 0 || t2 < 0 || t3 < 0;
            if has_pos && has_neg {
                continue;
            }
            if t1 == 0 || t2 == 0 || t3 == 0 {
                // Through an edge or a vertex: try another direction.
                continue 'directions;
            }
            crossings += 1;
        }
        return if crossings % 2 == 1 {
            Containment::Inside
        } else {
            Containment::Outside
        };
    }
    // Every direction hit an edge exactly (practically impossible): fall back to the winding
    // number in floating point.
    if winding_number(verts, tris, &approx).abs() > 0.5 {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

/// Generalised winding number of a closed mesh around `p`, in floating point.
fn winding_number(verts: &[P3], tris: &[[u32; 3]], p: &P3) -> f64 {
    let mut total = 0.0;
    for t in tris {
        let v: Vec<P3> = t
            .iter()
            .map(|&i| {
                let q = verts[i as usize];
                [q[0] - p[0], q[1] - p[1], q[2] - p[2]]
            })
            .collect();
        let len = |a: &P3| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let dot = |a: &P3, b: &P3| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let (a, b, c) = (&v[0], &v[1], &v[2]);
        let det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]);
        let (la, lb, lc) = (len(a), len(b), len(c));
        let den = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
        total += 2.0 * det.atan2(den);
    }
    total / (4.0 * std::f64::consts::PI)
}

/// How two closed triangles (of different solids, both oriented outward) meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TriContact {
    /// No common point.
    Disjoint,
    /// Common points, but no evidence of overlapping solids: contact along edges or vertices,
    /// or coplanar faces facing opposite ways.
    Touch,
    /// The triangles cross transversally through both interiors, or are coplanar, facing the
    /// same way, with overlapping interiors: the solids they bound overlap.
    Cross,
}

/// The end points of `t ∩ plane(other)` as pairs `(hi, lo)` of corner indices: the point is
/// where the edge from `hi` to `lo` meets the plane, `hi` on the higher side (or on the plane).
fn plane_cut(s: &[i8; 3]) -> ([(usize, usize); 2], usize) {
    let mut out = [(0, 0); 2];
    let mut n = 0;
    for i in 0..3 {
        if s[i] == 0 {
            // A corner on the plane: pair it with any corner off the plane.
            if let Some(j) = (0..3).find(|&j| s[j] != 0)
                && n < 2
            {
                out[n] = if s[j] > 0 { (j, i) } else { (i, j) };
                n += 1;
            }
        }
    }
    for i in 0..3 {
        let j = (i + 1) % 3;
        if s[i] * s[j] < 0 && n < 2 {
            out[n] = if s[i] > 0 { (i, j) } else { (j, i) };
            n += 1;
        }
    }
    (out, n)
}

/// Contact of two non-coplanar triangles along the line of their planes.
struct LineContact {
    /// The closed triangles share a point.
    meet: bool,
    /// They share a segment of positive length.
    segment: bool,
    /// They share a point interior to both (transversal crossing).
    cross: bool,
}

fn line_contact(a: &[&P3; 3], b: &[&P3; 3], sa: &[i8; 3], sb: &[i8; 3]) -> LineContact {
    let (ca, na) = plane_cut(sa);
    let (cb, nb) = plane_cut(sb);
    // cmp > 0: the B point is further along the line than the A point.
    let mut x_ge_y = false;
    let mut y_ge_x = false;
    let mut x_gt_y = false;
    let mut y_gt_x = false;
    for &(ah, al) in &ca[..na] {
        for &(bh, bl) in &cb[..nb] {
            let c = orient3(a[ah], a[al], b[bh], b[bl]);
            x_ge_y |= c <= 0;
            y_ge_x |= c >= 0;
            x_gt_y |= c < 0;
            y_gt_x |= c > 0;
        }
    }
    let meet = x_ge_y && y_ge_x;
    let segment = na == 2 && nb == 2 && x_gt_y && y_gt_x;
    let strict = |s: &[i8; 3]| s.contains(&1) && s.contains(&-1);
    LineContact {
        meet,
        segment,
        cross: segment && strict(sa) && strict(sb),
    }
}

fn side_signs(t: &[&P3; 3], plane: &[&P3; 3]) -> [i8; 3] {
    [
        orient3(plane[0], plane[1], plane[2], t[0]),
        orient3(plane[0], plane[1], plane[2], t[1]),
        orient3(plane[0], plane[1], plane[2], t[2]),
    ]
}

fn all_one_side(s: &[i8; 3]) -> bool {
    (s[0] > 0 && s[1] > 0 && s[2] > 0) || (s[0] < 0 && s[1] < 0 && s[2] < 0)
}

/// Projects two coplanar triangles to 2D (counter-clockwise) and says whether the first faced
/// the same way as the second.
fn coplanar_pair(a: &[&P3; 3], b: &[&P3; 3]) -> (Vec<P2>, Vec<P2>, bool) {
    let (axis, oa) = dominant_axis(a[0], a[1], a[2]);
    let mut pa: Vec<P2> = a.iter().map(|p| project(p, axis)).collect();
    let mut pb: Vec<P2> = b.iter().map(|p| project(p, axis)).collect();
    let ob = poly2::orient(&pb[0], &pb[1], &pb[2]);
    if oa < 0 {
        pa.reverse();
    }
    if ob < 0 {
        pb.reverse();
    }
    (pa, pb, oa == ob)
}

/// Exact contact of two non-degenerate closed triangles of different outward-oriented solids.
pub fn tri_tri(a: &[&P3; 3], b: &[&P3; 3]) -> TriContact {
    let sa = side_signs(a, b);
    if all_one_side(&sa) {
        return TriContact::Disjoint;
    }
    let sb = side_signs(b, a);
    if all_one_side(&sb) {
        return TriContact::Disjoint;
    }
    if sa == [0, 0, 0] {
        let (pa, pb, same_facing) = coplanar_pair(a, b);
        return match poly2::polygon_relation(&pa, &pb) {
            PairRelation::Disjoint => TriContact::Disjoint,
            PairRelation::Touching => TriContact::Touch,
            PairRelation::Overlapping if same_facing => TriContact::Cross,
            PairRelation::Overlapping => TriContact::Touch,
        };
    }
    let c = line_contact(a, b, &sa, &sb);
    if c.cross {
        TriContact::Cross
    } else if c.meet {
        TriContact::Touch
    } else {
        TriContact::Disjoint
    }
}

/// Whether closed convex cones at `v` spanned by counter-clockwise `(u1, w1)` and `(u2, w2)`
/// share a direction.
fn cones_share_direction(v: &P2, u1: &P2, w1: &P2, u2: &P2, w2: &P2) -> bool {
    let in_cone =
        |u: &P2, w: &P2, r: &P2| poly2::orient(v, u, r) >= 0 && poly2::orient(v, r, w) >= 0;
    in_cone(u1, w1, u2) || in_cone(u1, w1, w2) || in_cone(u2, w2, u1) || in_cone(u2, w2, w1)
}

/// Whether two triangles of one mesh meet where a non-self-intersecting surface's triangles must
/// not (beyond their shared vertices and edge).
fn triangles_conflict(verts: &[P3], t1: &[u32; 3], t2: &[u32; 3]) -> bool {
    let shared: Vec<(usize, usize)> = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .filter(|&(i, j)| t1[i] == t2[j])
        .collect();
    let p = |t: &[u32; 3], i: usize| &verts[t[i] as usize];
    let a = [p(t1, 0), p(t1, 1), p(t1, 2)];
    let b = [p(t2, 0), p(t2, 1), p(t2, 2)];
    match shared.len() {
        0 => tri_tri(&a, &b) != TriContact::Disjoint,
        1 => {
            let (i, j) = shared[0];
            let sa = side_signs(&a, &b);
            let sb = side_signs(&b, &a);
            if sa == [0, 0, 0] {
                let (axis, oa) = dominant_axis(a[0], a[1], a[2]);
                let ob = poly2::orient(
                    &project(b[0], axis),
                    &project(b[1], axis),
                    &project(b[2], axis),
                );
                let cone = |t: &[&P3; 3], k: usize, o: i8| {
                    let (u, w) = (project(t[(k + 1) % 3], axis), project(t[(k + 2) % 3], axis));
                    if o > 0 { (u, w) } else { (w, u) }
                };
                let v = project(a[i], axis);
                let (u1, w1) = cone(&a, i, oa);
                let (u2, w2) = cone(&b, j, ob);
                cones_share_direction(&v, &u1, &w1, &u2, &w2)
            } else {
                line_contact(&a, &b, &sa, &sb).segment
            }
        }
        2 => {
            let x = (0..3)
                .find(|&k| !shared.iter().any(|s| s.0 == k))
                .unwrap_or(0);
            let y = (0..3)
                .find(|&k| !shared.iter().any(|s| s.1 == k))
                .unwrap_or(0);
            let (u, w) = (a[shared[0].0], a[shared[1].0]);
            if orient3(u, w, a[x], b[y]) != 0 {
                return false;
            }
            let (axis, _) = dominant_axis(a[0], a[1], a[2]);
            let (pu, pw) = (project(u, axis), project(w, axis));
            poly2::orient(&pu, &pw, &project(a[x], axis))
                * poly2::orient(&pu, &pw, &project(b[y], axis))
                > 0
        }
        _ => true,
    }
}

/// Boxes of the triangles of a mesh.
pub fn triangle_boxes(verts: &[P3], tris: &[[u32; 3]]) -> Vec<Aabb<3>> {
    tris.iter()
        .map(|t| Aabb::of_points(t.iter().map(|&i| &verts[i as usize])))
        .collect()
}

/// Float signed volume of a set of triangles (6 times, relative to `origin`).
fn volume6(verts: &[P3], tris: &[[u32; 3]], ids: &[usize], origin: &P3) -> f64 {
    let mut v = 0.0;
    for &t in ids {
        let [a, b, c] = tris[t].map(|i| {
            let p = verts[i as usize];
            [p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]]
        });
        v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0])
            + a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    v
}

/// Checks that a triangle mesh is a valid solid boundary and returns its triangles oriented
/// outward (each closed surface flipped if needed; nested surfaces alternate, so a cavity's
/// surface faces into the cavity).
///
/// Fails with the kind of problem and a message naming the triangles, edges or vertices.
pub fn check_mesh(verts: &[P3], tris: &[[u32; 3]]) -> Result<Vec<[u32; 3]>, (ProblemKind, String)> {
    if tris.is_empty() {
        return Err((ProblemKind::NoVolume, "the mesh has no triangles".into()));
    }
    for (k, t) in tris.iter().enumerate() {
        if let Some(&i) = t.iter().find(|&&i| i as usize >= verts.len()) {
            return Err((
                ProblemKind::DegenerateTriangle,
                format!(
                    "triangle {k} uses vertex {i}, but there are {} vertices",
                    verts.len()
                ),
            ));
        }
        if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
            return Err((
                ProblemKind::DegenerateTriangle,
                format!("triangle {k} {t:?} repeats a vertex"),
            ));
        }
        let [a, b, c] = t.map(|i| &verts[i as usize]);
        if degenerate(a, b, c) {
            return Err((
                ProblemKind::DegenerateTriangle,
                format!("triangle {k} {t:?} has no area (its corners are collinear)"),
            ));
        }
    }
    // Edges: each undirected edge on exactly two triangles, traversed in opposite directions.
    let mut edges: BTreeMap<(u32, u32), Vec<(usize, bool)>> = BTreeMap::new();
    for (k, t) in tris.iter().enumerate() {
        for e in 0..3 {
            let (u, v) = (t[e], t[(e + 1) % 3]);
            edges
                .entry((u.min(v), u.max(v)))
                .or_default()
                .push((k, u < v));
        }
    }
    for (&(u, v), uses) in &edges {
        match uses.len() {
            1 => {
                return Err((
                    ProblemKind::OpenMesh,
                    format!(
                        "the mesh is not closed: edge {u}-{v} belongs to triangle {} only",
                        uses[0].0
                    ),
                ));
            }
            2 if uses[0].1 == uses[1].1 => {
                return Err((
                    ProblemKind::InconsistentOrientation,
                    format!(
                        "triangles {} and {} are oriented inconsistently (both traverse edge {u}-{v} the same way)",
                        uses[0].0, uses[1].0
                    ),
                ));
            }
            2 => {}
            n => {
                return Err((
                    ProblemKind::NonManifold,
                    format!("the mesh is not manifold: edge {u}-{v} belongs to {n} triangles"),
                ));
            }
        }
    }
    // Vertices: the triangles around each vertex form one fan.
    let mut fans: BTreeMap<u32, BTreeMap<u32, u32>> = BTreeMap::new();
    for t in tris {
        for e in 0..3 {
            fans.entry(t[e])
                .or_default()
                .insert(t[(e + 1) % 3], t[(e + 2) % 3]);
        }
    }
    for (&v, fan) in &fans {
        let Some((&first, _)) = fan.iter().next() else {
            continue;
        };
        let mut cur = first;
        let mut steps = 0;
        while let Some(&next) = fan.get(&cur) {
            cur = next;
            steps += 1;
            if cur == first || steps > fan.len() {
                break;
            }
        }
        if steps != fan.len() {
            return Err((
                ProblemKind::NonManifold,
                format!(
                    "the mesh is not manifold at vertex {v}: its triangles form more than one fan"
                ),
            ));
        }
    }
    // Self-intersections.
    let boxes = triangle_boxes(verts, tris);
    let mut clash = None;
    sweep_pairs(&boxes, 0.0, |i, j| {
        if triangles_conflict(verts, &tris[i], &tris[j]) {
            clash = Some((i, j));
            None
        } else {
            Some(0.0)
        }
    });
    if let Some((i, j)) = clash {
        return Err((
            ProblemKind::SelfIntersectingMesh,
            format!("the mesh intersects itself: triangles {i} and {j} meet"),
        ));
    }
    // Closed surfaces (connected through edges), their volumes and nesting.
    let shells = shells(tris, &edges);
    let mut out = tris.to_vec();
    let mut volumes = Vec::with_capacity(shells.len());
    for (k, shell) in shells.iter().enumerate() {
        let origin = verts[tris[shell[0]][0] as usize];
        let v = volume6(verts, tris, shell, &origin);
        if v == 0.0 || !v.is_finite() {
            return Err((
                ProblemKind::NoVolume,
                format!("closed surface {k} of the mesh encloses no volume"),
            ));
        }
        volumes.push(v);
    }
    for (k, shell) in shells.iter().enumerate() {
        let depth = if shells.len() == 1 {
            0
        } else {
            let probe = verts[tris[shell[0]][0] as usize];
            shells
                .iter()
                .enumerate()
                .filter(|&(m, _)| m != k)
                .filter(|(_, other)| {
                    let sub: Vec<[u32; 3]> = other.iter().map(|&t| tris[t]).collect();
                    let sub_boxes: Vec<Aabb<3>> = other.iter().map(|&t| boxes[t]).collect();
                    let bbox = sub_boxes
                        .iter()
                        .skip(1)
                        .fold(sub_boxes[0], |a, b| a.union(b));
                    point_in_mesh(verts, &sub, &sub_boxes, &bbox, QueryPoint::At(probe))
                        == Containment::Inside
                })
                .count()
        };
        let want_positive = depth % 2 == 0;
        if (volumes[k] > 0.0) != want_positive {
            for &t in shell {
                out[t].swap(1, 2);
            }
        }
    }
    Ok(out)
}

/// Triangle indices of each edge-connected component, in order of their first triangle.
fn shells(tris: &[[u32; 3]], edges: &BTreeMap<(u32, u32), Vec<(usize, bool)>>) -> Vec<Vec<usize>> {
    let mut parent: Vec<usize> = (0..tris.len()).collect();
    fn find(parent: &mut [usize], mut x: usize) -> usize {
        while parent[x] != x {
            parent[x] = parent[parent[x]];
            x = parent[x];
        }
        x
    }
    for uses in edges.values() {
        for w in uses.windows(2) {
            let (a, b) = (find(&mut parent, w[0].0), find(&mut parent, w[1].0));
            if a != b {
                parent[a.max(b)] = a.min(b);
            }
        }
    }
    let mut groups: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for t in 0..tris.len() {
        let r = find(&mut parent, t);
        groups.entry(r).or_default().push(t);
    }
    groups.into_values().collect()
}

/// A validated mesh with its boxes, as the overlap test needs it.
pub struct MeshView<'a> {
    /// Vertex positions.
    pub verts: &'a [P3],
    /// Outward triangles.
    pub tris: &'a [[u32; 3]],
    /// Boxes of the triangles.
    pub boxes: &'a [Aabb<3>],
    /// Box of the mesh.
    pub bbox: Aabb<3>,
}

impl MeshView<'_> {
    fn contains(&self, p: QueryPoint<'_>) -> Containment {
        point_in_mesh(self.verts, self.tris, self.boxes, &self.bbox, p)
    }
}

/// Does some boundary point of `a` lie strictly inside `b`, judged by its vertices, and then
/// (exactly) by the midpoints of edges and centroids of triangles whose corners all lie on `b`'s
/// boundary?
fn boundary_enters(a: &MeshView<'_>, b: &MeshView<'_>) -> bool {
    let mut on_b = vec![false; a.verts.len()];
    let used: std::collections::BTreeSet<u32> = a.tris.iter().flatten().copied().collect();
    for &v in &used {
        let p = a.verts[v as usize];
        if !b.bbox.contains(&p) {
            continue;
        }
        match b.contains(QueryPoint::At(p)) {
            Containment::Inside => return true,
            Containment::Boundary => on_b[v as usize] = true,
            Containment::Outside => {}
        }
    }
    let mut seen_edges = std::collections::BTreeSet::new();
    for t in a.tris {
        for e in 0..3 {
            let (u, v) = (t[e], t[(e + 1) % 3]);
            if on_b[u as usize] && on_b[v as usize] && seen_edges.insert((u.min(v), u.max(v))) {
                let pts = [a.verts[u as usize], a.verts[v as usize]];
                if b.contains(QueryPoint::Mean(&pts)) == Containment::Inside {
                    return true;
                }
            }
        }
        if t.iter().all(|&i| on_b[i as usize]) {
            let pts = t.map(|i| a.verts[i as usize]);
            if b.contains(QueryPoint::Mean(&pts)) == Containment::Inside {
                return true;
            }
        }
    }
    false
}

/// Relation between two valid outward meshes: interiors intersect, only boundaries meet, or
/// apart. Exact for transversal crossings, coplanar faces and containment; see the module docs.
pub fn mesh_relation(a: &MeshView<'_>, b: &MeshView<'_>) -> PairRelation {
    if !a.bbox.intersects(&b.bbox) {
        return PairRelation::Disjoint;
    }
    let mut crossing = false;
    let mut touching = false;
    sweep_between(a.boxes, b.boxes, |i, j| {
        let ta = a.tris[i].map(|k| &a.verts[k as usize]);
        let tb = b.tris[j].map(|k| &b.verts[k as usize]);
        match tri_tri(&ta, &tb) {
            TriContact::Disjoint => true,
            TriContact::Touch => {
                touching = true;
                true
            }
            TriContact::Cross => {
                crossing = true;
                false
            }
        }
    });
    if crossing {
        return PairRelation::Overlapping;
    }
    if !touching {
        let probe = |m: &MeshView<'_>| m.verts[m.tris[0][0] as usize];
        let contained = b.contains(QueryPoint::At(probe(a))) == Containment::Inside
            || a.contains(QueryPoint::At(probe(b))) == Containment::Inside;
        return if contained {
            PairRelation::Overlapping
        } else {
            PairRelation::Disjoint
        };
    }
    if boundary_enters(a, b) || boundary_enters(b, a) {
        PairRelation::Overlapping
    } else {
        PairRelation::Touching
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(lo: P3, hi: P3) -> (Vec<P3>, Vec<[u32; 3]>) {
        super::super::shapes::box_mesh(&lo, &hi)
    }

    #[test]
    fn point_in_cube() {
        let (v, t) = cube([0.0; 3], [1.0; 3]);
        let boxes = triangle_boxes(&v, &t);
        let bb = Aabb::of_points(&v);
        let q = |p: P3| point_in_mesh(&v, &t, &boxes, &bb, QueryPoint::At(p));
        assert_eq!(q([0.5, 0.5, 0.5]), Containment::Inside);
        assert_eq!(q([0.5, 0.5, 1.0]), Containment::Boundary);
        assert_eq!(q([1.0, 1.0, 1.0]), Containment::Boundary);
        assert_eq!(q([0.5, 0.5, 1.5]), Containment::Outside);
        // Diagonal of a face: on the boundary of both triangles.
        assert_eq!(q([0.5, 0.5, 0.0]), Containment::Boundary);
        let mid = [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]];
        assert_eq!(
            point_in_mesh(&v, &t, &boxes, &bb, QueryPoint::Mean(&mid)),
            Containment::Inside
        );
        let on_face = [[0.0, 0.0, 1.0], [1.0, 1.0, 1.0]];
        assert_eq!(
            point_in_mesh(&v, &t, &boxes, &bb, QueryPoint::Mean(&on_face)),
            Containment::Boundary
        );
    }

    #[test]
    fn cube_is_valid_and_flipped_cube_is_reoriented() {
        let (v, t) = cube([0.0; 3], [1.0; 3]);
        assert_eq!(check_mesh(&v, &t).unwrap(), t);
        let flipped: Vec<[u32; 3]> = t.iter().map(|t| [t[0], t[2], t[1]]).collect();
        assert_eq!(check_mesh(&v, &flipped).unwrap(), t);
    }

    #[test]
    fn triangle_contacts() {
        let a = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]];
        let r = |a: &[P3; 3], b: &[P3; 3]| tri_tri(&[&a[0], &a[1], &a[2]], &[&b[0], &b[1], &b[2]]);
        // Piercing.
        let b = [[0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.5, 0.2, 0.0]];
        assert_eq!(r(&a, &b), TriContact::Cross);
        // Resting a vertex on the face.
        let b = [[0.5, 0.5, 0.0], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0]];
        assert_eq!(r(&a, &b), TriContact::Touch);
        // Apart.
        let b = [[0.5, 0.5, 0.1], [0.5, 0.5, 1.0], [1.0, 0.2, 1.0]];
        assert_eq!(r(&a, &b), TriContact::Disjoint);
        // X crossing through edge points of both (degenerate for a piercing test).
        let b = [[1.0, -1.0, -1.0], [1.0, -1.0, 1.0], [1.0, 3.0, 0.0]];
        assert_eq!(r(&a, &b), TriContact::Cross);
        // Coplanar, same facing, overlapping: solids overlap.
        let b = [[0.5, 0.5, 0.0], [2.5, 0.5, 0.0], [0.5, 2.5, 0.0]];
        assert_eq!(r(&a, &b), TriContact::Cross);
        // Coplanar, opposite facing: face contact.
        let b = [[0.5, 0.5, 0.0], [0.5, 2.5, 0.0], [2.5, 0.5, 0.0]];
        assert_eq!(r(&a, &b), TriContact::Touch);
    }
}
