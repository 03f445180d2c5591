//! Exact 2D polygon geometry: point in polygon, segment contacts, simplicity, orientation, the
//! overlap relation between two polygons, and ear-clipping triangulation. Every decision is made
//! with the exact [`orient2d`] sign; no tolerance anywhere.

use finer_triangulate::predicates::{orient2d, sign};

use super::sweep::{Aabb, sweep_between, sweep_pairs};
use super::{Containment, PairRelation};

/// A point in the plane.
pub type P2 = [f64; 2];

/// Exact sign of `orient2d(a, b, c)`: 1 counter-clockwise, -1 clockwise, 0 collinear.
#[inline]
pub fn orient(a: &P2, b: &P2, c: &P2) -> i8 {
    sign(orient2d(a, b, c))
}

/// Whether `p` lies in the closed axis box spanned by `a` and `b`.
#[inline]
fn in_span(a: &P2, b: &P2, p: &P2) -> bool {
    a[0].min(b[0]) <= p[0]
        && p[0] <= a[0].max(b[0])
        && a[1].min(b[1]) <= p[1]
        && p[1] <= a[1].max(b[1])
}

/// Whether `p` lies on the closed segment `ab`.
#[inline]
pub fn on_segment(a: &P2, b: &P2, p: &P2) -> bool {
    in_span(a, b, p) && orient(a, b, p) == 0
}

/// The axis along which `a` and `b` differ (x if both do).
#[inline]
fn main_axis(a: &P2, b: &P2) -> usize {
    if a[0] != b[0] { 0 } else { 1 }
}

/// How two closed segments meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentContact {
    /// No common point.
    None,
    /// They cross at one point interior to both, transversally.
    Proper,
    /// They share points, but do not cross properly: an end point on the other segment, or a
    /// collinear overlap (possibly of positive length).
    Touch,
}

/// How the closed segments `ab` and `cd` meet (both of positive length).
pub fn segment_contact(a: &P2, b: &P2, c: &P2, d: &P2) -> SegmentContact {
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    if o1 != 0 && o1 == o2 {
        return SegmentContact::None;
    }
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    if o3 != 0 && o3 == o4 {
        return SegmentContact::None;
    }
    if o1 * o2 < 0 && o3 * o4 < 0 {
        return SegmentContact::Proper;
    }
    let touches = (o1 == 0 && in_span(a, b, c))
        || (o2 == 0 && in_span(a, b, d))
        || (o3 == 0 && in_span(c, d, a))
        || (o4 == 0 && in_span(c, d, b));
    if touches {
        SegmentContact::Touch
    } else {
        SegmentContact::None
    }
}

/// Exact point-in-polygon for a simple polygon of either orientation.
pub fn point_in_polygon(poly: &[P2], p: &P2) -> Containment {
    let n = poly.len();
    let mut inside = false;
    for i in 0..n {
        let a = &poly[i];
        let b = &poly[(i + 1) % n];
        if on_segment(a, b, p) {
            return Containment::Boundary;
        }
        if (a[1] > p[1]) != (b[1] > p[1]) {
            // The edge crosses the horizontal line through p; p is not on it, so o != 0.
            let o = orient(a, b, p);
            if (b[1] > a[1]) == (o > 0) {
                inside = !inside;
            }
        }
    }
    if inside {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

/// Exact orientation of a simple polygon: 1 counter-clockwise, -1 clockwise, 0 when degenerate
/// (the lexicographically smallest vertex is collinear with its neighbours, which a simple
/// polygon never has).
pub fn orientation(poly: &[P2]) -> i8 {
    let n = poly.len();
    if n < 3 {
        return 0;
    }
    let mut k = 0;
    for i in 1..n {
        if (poly[i][0], poly[i][1]) < (poly[k][0], poly[k][1]) {
            k = i;
        }
    }
    orient(&poly[(k + n - 1) % n], &poly[k], &poly[(k + 1) % n])
}

/// Boxes of the edges `i -> i+1` of a closed polygon.
pub fn edge_boxes(poly: &[P2]) -> Vec<Aabb<2>> {
    let n = poly.len();
    (0..n)
        .map(|i| Aabb::of_points([&poly[i], &poly[(i + 1) % n]]))
        .collect()
}

/// Why a vertex list is not a simple polygon.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PolygonProblem {
    /// Fewer than 3 vertices.
    TooFew(usize),
    /// Vertex `i` equals the next one (`j`, cyclically: the last repeating the first included).
    Repeated(usize, usize),
    /// Edges `i -> i+1` and `j -> j+1` cross or touch (or two neighbours fold back).
    Crossing(usize, usize),
}

/// Checks that `poly` is a simple polygon: at least 3 vertices, no repeated neighbours, and no
/// two edges meeting except neighbours at their shared vertex. Exact.
pub fn check_simple(poly: &[P2]) -> Result<(), PolygonProblem> {
    let n = poly.len();
    if n < 3 {
        return Err(PolygonProblem::TooFew(n));
    }
    for i in 0..n {
        let j = (i + 1) % n;
        if poly[i] == poly[j] {
            return Err(PolygonProblem::Repeated(i, j));
        }
    }
    let boxes = edge_boxes(poly);
    let mut problem = None;
    sweep_pairs(&boxes, 0.0, |i, j| {
        if edges_conflict(poly, i, j) {
            problem = Some(PolygonProblem::Crossing(i, j));
            None
        } else {
            Some(0.0)
        }
    });
    match problem {
        Some(p) => Err(p),
        None => Ok(()),
    }
}

/// Whether edges `i` and `j` (`i < j`) of a closed polygon meet where a simple polygon's edges
/// must not.
fn edges_conflict(poly: &[P2], i: usize, j: usize) -> bool {
    let n = poly.len();
    let (a, b) = (&poly[i], &poly[(i + 1) % n]);
    let (c, d) = (&poly[j], &poly[(j + 1) % n]);
    let adjacent_ij = (i + 1) % n == j;
    let adjacent_ji = (j + 1) % n == i;
    if adjacent_ij || adjacent_ji {
        // Shared vertex v, other ends p and q: they conflict only when folding back onto each
        // other (collinear, p and q on the same side of v). With n == 3 both adjacencies hold;
        // one check per shared vertex suffices since a fold shows at either.
        let check = |p: &P2, v: &P2, q: &P2| -> bool {
            if orient(p, v, q) != 0 {
                return false;
            }
            let k = main_axis(p, v);
            (p[k] - v[k]).signum() == (q[k] - v[k]).signum()
        };
        let mut bad = false;
        if adjacent_ij {
            bad |= check(a, b, d);
        }
        if adjacent_ji {
            bad |= check(c, d, b);
        }
        return bad;
    }
    segment_contact(a, b, c, d) != SegmentContact::None
}

/// Where a boundary point of polygon P sits on polygon Q's boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum OnQ {
    /// At vertex k of Q.
    Vertex(usize),
    /// In the interior of edge k of Q.
    Edge(usize),
}

/// Side of Q (counter-clockwise) that the direction from `s` (on Q's boundary at `at`) towards
/// `t` goes into, just after leaving `s`.
fn cone_side(q: &[P2], at: OnQ, s: &P2, t: &P2) -> Containment {
    let n = q.len();
    match at {
        OnQ::Edge(k) => match orient(&q[k], &q[(k + 1) % n], t) {
            0 => Containment::Boundary,
            o if o > 0 => Containment::Inside,
            _ => Containment::Outside,
        },
        OnQ::Vertex(k) => {
            let prev = &q[(k + n - 1) % n];
            let next = &q[(k + 1) % n];
            let along = |u: &P2| -> bool {
                if orient(s, u, t) != 0 {
                    return false;
                }
                let a = main_axis(s, u);
                (u[a] - s[a]).signum() == (t[a] - s[a]).signum()
            };
            if along(next) || along(prev) {
                return Containment::Boundary;
            }
            let left_of_out = orient(s, next, t) > 0;
            let left_of_in = orient(prev, s, t) > 0;
            let inside = if orient(prev, s, next) >= 0 {
                left_of_out && left_of_in
            } else {
                left_of_out || left_of_in
            };
            if inside {
                Containment::Inside
            } else {
                Containment::Outside
            }
        }
    }
}

/// What the boundary of P does relative to Q.
struct BoundaryReport {
    /// Some piece of P's boundary is strictly inside Q.
    enters: bool,
    /// Every piece of P's boundary lies on Q's boundary.
    all_on_boundary: bool,
}

/// Classifies the pieces of P's boundary against Q, given the split points (vertices of Q lying
/// on each edge of P) and where each vertex of P lies on Q's boundary (if it does).
fn classify_boundary(
    p: &[P2],
    q: &[P2],
    splits: &mut [Vec<(P2, OnQ)>],
    vertex_on_q: &[Option<OnQ>],
) -> BoundaryReport {
    let n = p.len();
    let mut vertex_class: Vec<Option<Containment>> = vec![None; n];
    let mut class_of = |i: usize| -> Containment {
        *vertex_class[i].get_or_insert_with(|| point_in_polygon(q, &p[i]))
    };
    let mut all_on_boundary = true;
    for i in 0..n {
        let j = (i + 1) % n;
        let (a, b) = (p[i], p[j]);
        let k = main_axis(&a, &b);
        let forward = b[k] > a[k];
        let list = &mut splits[i];
        list.sort_by(|x, y| {
            let o = x.0[k].total_cmp(&y.0[k]);
            if forward { o } else { o.reverse() }
        });
        list.dedup_by(|x, y| x.0 == y.0);
        // Pieces: a -> s1 -> s2 ... -> b, each with where its ends are on Q's boundary.
        let mut points: Vec<(P2, Option<OnQ>, Option<usize>)> = Vec::with_capacity(list.len() + 2);
        points.push((a, vertex_on_q[i], Some(i)));
        for (pt, at) in list.iter() {
            if *pt != a && *pt != b {
                points.push((*pt, Some(*at), None));
            }
        }
        points.push((b, vertex_on_q[j], Some(j)));
        for w in points.windows(2) {
            let (s, s_at, s_vertex) = w[0];
            let (t, t_at, t_vertex) = w[1];
            let class = match (s_at, t_at) {
                (None, _) => match s_vertex {
                    Some(v) => class_of(v),
                    None => point_in_polygon(q, &s),
                },
                (_, None) => match t_vertex {
                    Some(v) => class_of(v),
                    None => point_in_polygon(q, &t),
                },
                (Some(at), Some(_)) => cone_side(q, at, &s, &t),
            };
            match class {
                Containment::Inside => {
                    return BoundaryReport {
                        enters: true,
                        all_on_boundary: false,
                    };
                }
                Containment::Outside => all_on_boundary = false,
                Containment::Boundary => {}
            }
        }
    }
    BoundaryReport {
        enters: false,
        all_on_boundary,
    }
}

/// Exact relation between two simple, counter-clockwise polygons: whether their interiors
/// intersect (`Overlapping`), or only their boundaries meet (`Touching`), or neither.
///
/// Handles every degenerate case exactly: collinear shared edges (from inside or outside),
/// vertices on edges, containment, identical polygons.
pub fn polygon_relation(p: &[P2], q: &[P2]) -> PairRelation {
    let bp = Aabb::of_points(p);
    let bq = Aabb::of_points(q);
    if !bp.intersects(&bq) {
        return PairRelation::Disjoint;
    }
    let (np, nq) = (p.len(), q.len());
    let ep = edge_boxes(p);
    let eq = edge_boxes(q);
    let mut proper = false;
    let mut touching = false;
    let mut splits_p: Vec<Vec<(P2, OnQ)>> = vec![Vec::new(); np];
    let mut splits_q: Vec<Vec<(P2, OnQ)>> = vec![Vec::new(); nq];
    let mut p_on_q: Vec<Option<OnQ>> = vec![None; np];
    let mut q_on_p: Vec<Option<OnQ>> = vec![None; nq];
    sweep_between(&ep, &eq, |i, j| {
        let (a, b) = (&p[i], &p[(i + 1) % np]);
        let (c, d) = (&q[j], &q[(j + 1) % nq]);
        match segment_contact(a, b, c, d) {
            SegmentContact::None => true,
            SegmentContact::Proper => {
                proper = true;
                false
            }
            SegmentContact::Touch => {
                touching = true;
                // Vertices of Q on edge i of P, and vertices of P on edge j of Q.
                for (qi, qv) in [(j, c), ((j + 1) % nq, d)] {
                    if on_segment(a, b, qv) {
                        if qv == a {
                            p_on_q[i] = Some(OnQ::Vertex(qi));
                        } else if qv == b {
                            p_on_q[(i + 1) % np] = Some(OnQ::Vertex(qi));
                        } else {
                            splits_p[i].push((*qv, OnQ::Vertex(qi)));
                            q_on_p[qi].get_or_insert(OnQ::Edge(i));
                        }
                    }
                }
                for (pi, pv) in [(i, a), ((i + 1) % np, b)] {
                    if on_segment(c, d, pv) {
                        if pv == c {
                            q_on_p[j] = Some(OnQ::Vertex(pi));
                        } else if pv == d {
                            q_on_p[(j + 1) % nq] = Some(OnQ::Vertex(pi));
                        } else {
                            splits_q[j].push((*pv, OnQ::Vertex(pi)));
                            p_on_q[pi].get_or_insert(OnQ::Edge(j));
                        }
                    }
                }
                true
            }
        }
    });
    if proper {
        return PairRelation::Overlapping;
    }
    if !touching {
        // Boundaries apart: either one contains the other, or they are disjoint.
        let contained = point_in_polygon(q, &p[0]) == Containment::Inside
            || point_in_polygon(p, &q[0]) == Containment::Inside;
        return if contained {
            PairRelation::Overlapping
        } else {
            PairRelation::Disjoint
        };
    }
    // A vertex recorded as lying on an edge interior may also be a vertex of the other polygon
    // seen from a neighbouring edge pair; vertex locations win.
    let rp = classify_boundary(p, q, &mut splits_p, &p_on_q);
    if rp.enters {
        return PairRelation::Overlapping;
    }
    let rq = classify_boundary(q, p, &mut splits_q, &q_on_p);
    if rq.enters || rp.all_on_boundary || rq.all_on_boundary {
        // All of one boundary on the other's: two Jordan curves, one inside the other, are equal.
        return PairRelation::Overlapping;
    }
    PairRelation::Touching
}

/// Triangulates a simple counter-clockwise polygon by ear clipping with exact predicates.
/// Returns counter-clockwise triangles of vertex indices, or `None` if no ear is found (which
/// does not happen for simple polygons).
pub fn ear_clip(poly: &[P2]) -> Option<Vec<[u32; 3]>> {
    let n = poly.len();
    let mut remaining: Vec<usize> = (0..n).collect();
    let mut triangles = Vec::with_capacity(n.saturating_sub(2));
    let mut start = 0usize;
    while remaining.len() > 3 {
        let m = remaining.len();
        let mut clipped = false;
        for step in 0..m {
            let k = (start + step) % m;
            let (ip, ic, inx) = (
                remaining[(k + m - 1) % m],
                remaining[k],
                remaining[(k + 1) % m],
            );
            let (a, b, c) = (&poly[ip], &poly[ic], &poly[inx]);
            if orient(a, b, c) <= 0 {
                continue;
            }
            let blocked = remaining.iter().any(|&v| {
                if v == ip || v == ic || v == inx {
                    return false;
                }
                let x = &poly[v];
                if x == a || x == b || x == c {
                    return false;
                }
                orient(a, b, x) >= 0 && orient(b, c, x) >= 0 && orient(c, a, x) >= 0
            });
            if blocked {
                continue;
            }
            triangles.push([ip as u32, ic as u32, inx as u32]);
            remaining.remove(k);
            start = k % remaining.len();
            clipped = true;
            break;
        }
        if !clipped {
            return None;
        }
    }
    let (a, b, c) = (remaining[0], remaining[1], remaining[2]);
    if orient(&poly[a], &poly[b], &poly[c]) <= 0 {
        return None;
    }
    triangles.push([a as u32, b as u32, c as u32]);
    Some(triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<P2> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    #[test]
    fn point_in_polygon_cases() {
        let s = square(0.0, 0.0, 2.0, 2.0);
        assert_eq!(point_in_polygon(&s, &[1.0, 1.0]), Containment::Inside);
        assert_eq!(point_in_polygon(&s, &[2.0, 1.0]), Containment::Boundary);
        assert_eq!(point_in_polygon(&s, &[2.0, 2.0]), Containment::Boundary);
        assert_eq!(point_in_polygon(&s, &[3.0, 2.0]), Containment::Outside);
        assert_eq!(point_in_polygon(&s, &[-1.0, 0.0]), Containment::Outside);
        // Ray through a vertex of a concave polygon.
        let c = vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 2.0], [0.0, 4.0]];
        assert_eq!(point_in_polygon(&c, &[1.0, 2.0]), Containment::Inside);
        assert_eq!(point_in_polygon(&c, &[2.0, 3.0]), Containment::Outside);
        assert_eq!(point_in_polygon(&c, &[3.0, 2.0]), Containment::Inside);
    }

    #[test]
    fn simplicity() {
        assert!(check_simple(&square(0.0, 0.0, 1.0, 1.0)).is_ok());
        let bow = vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        assert!(matches!(
            check_simple(&bow),
            Err(PolygonProblem::Crossing(..))
        ));
        let flat = vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]];
        assert!(check_simple(&flat).is_err());
        let spike = vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
        assert!(check_simple(&spike).is_err());
        let collinear_ok = vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]];
        assert!(check_simple(&collinear_ok).is_ok());
        let touch = vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [2.0, 2.0],
            [4.0, 4.0],
            [0.0, 4.0],
            [2.0, 2.0],
        ];
        assert!(check_simple(&touch).is_err());
    }

    #[test]
    fn ear_clipping_covers_the_area() {
        let poly = vec![
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 4.0],
            [2.0, 1.0],
            [0.0, 4.0],
            [0.0, 2.0],
        ];
        let t = ear_clip(&poly).unwrap();
        assert_eq!(t.len(), poly.len() - 2);
        let area: f64 = t
            .iter()
            .map(|t| {
                orient2d(
                    &poly[t[0] as usize],
                    &poly[t[1] as usize],
                    &poly[t[2] as usize],
                )
            })
            .sum();
        let expected: f64 = (0..poly.len())
            .map(|i| {
                let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        assert!((area - expected).abs() < 1e-12);
    }
}
