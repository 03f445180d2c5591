//! Floating-point distances between points, segments and triangles (for feature sizes and
//! distance queries; no decision of the decomposition depends on them).

type V<const D: usize> = [f64; D];

#[inline]
fn sub<const D: usize>(a: &V<D>, b: &V<D>) -> V<D> {
    std::array::from_fn(|k| a[k] - b[k])
}

#[inline]
fn dot<const D: usize>(a: &V<D>, b: &V<D>) -> f64 {
    (0..D).map(|k| a[k] * b[k]).sum()
}

#[inline]
fn add_scaled<const D: usize>(a: &V<D>, s: f64, b: &V<D>) -> V<D> {
    std::array::from_fn(|k| a[k] + s * b[k])
}

/// Squared distance between two points.
#[inline]
pub fn dist2<const D: usize>(a: &V<D>, b: &V<D>) -> f64 {
    let d = sub(a, b);
    dot(&d, &d)
}

/// Squared distance from `p` to the closed segment `ab`.
pub fn point_segment2<const D: usize>(p: &V<D>, a: &V<D>, b: &V<D>) -> f64 {
    let ab = sub(b, a);
    let len2 = dot(&ab, &ab);
    if len2 == 0.0 {
        return dist2(p, a);
    }
    let t = (dot(&sub(p, a), &ab) / len2).clamp(0.0, 1.0);
    dist2(p, &add_scaled(a, t, &ab))
}

/// Squared distance between the closed segments `ab` and `cd` (Ericson, *Real-Time Collision
/// Detection*, 5.1.9).
pub fn segment_segment2<const D: usize>(a: &V<D>, b: &V<D>, c: &V<D>, d: &V<D>) -> f64 {
    let d1 = sub(b, a);
    let d2 = sub(d, c);
    let r = sub(a, c);
    let (aa, ee, ff) = (dot(&d1, &d1), dot(&d2, &d2), dot(&d2, &r));
    let (s, t);
    if aa <= f64::EPSILON * f64::EPSILON && ee <= f64::EPSILON * f64::EPSILON {
        return dist2(a, c);
    }
    if aa <= f64::EPSILON * f64::EPSILON {
        s = 0.0;
        t = (ff / ee).clamp(0.0, 1.0);
    } else {
        let cc = dot(&d1, &r);
        if ee <= f64::EPSILON * f64::EPSILON {
            t = 0.0;
            s = (-cc / aa).clamp(0.0, 1.0);
        } else {
            let bb = dot(&d1, &d2);
            let denom = aa * ee - bb * bb;
            let mut s0 = if denom > 0.0 {
                ((bb * ff - cc * ee) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t0 = (bb * s0 + ff) / ee;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-cc / aa).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((bb - cc) / aa).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    let p = add_scaled(a, s, &d1);
    let q = add_scaled(c, t, &d2);
    // Guard against the closed form's rounding: never worse than the end-point distances.
    dist2(&p, &q)
        .min(point_segment2(a, c, d))
        .min(point_segment2(b, c, d))
        .min(point_segment2(c, a, b))
        .min(point_segment2(d, a, b))
}

/// Squared distance between two closed 2D segments (0 when they intersect).
pub fn segment_segment2_2d(a: &V<2>, b: &V<2>, c: &V<2>, d: &V<2>) -> f64 {
    use super::poly2::{SegmentContact, segment_contact};
    if a != b && c != d && segment_contact(a, b, c, d) != SegmentContact::None {
        return 0.0;
    }
    point_segment2(a, c, d)
        .min(point_segment2(b, c, d))
        .min(point_segment2(c, a, b))
        .min(point_segment2(d, a, b))
}

fn cross(a: &V<3>, b: &V<3>) -> V<3> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Squared distance from `p` to the closed triangle `abc`.
pub fn point_triangle2(p: &V<3>, a: &V<3>, b: &V<3>, c: &V<3>) -> f64 {
    let n = cross(&sub(b, a), &sub(c, a));
    let nn = dot(&n, &n);
    let edges = point_segment2(p, a, b)
        .min(point_segment2(p, b, c))
        .min(point_segment2(p, c, a));
    if nn == 0.0 {
        return edges;
    }
    // Inside the prism over the triangle: the distance to the plane.
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|(u, v)| dot(&cross(&sub(v, u), &sub(p, u)), &n) >= 0.0);
    if inside {
        let h = dot(&sub(p, a), &n);
        (h * h / nn).min(edges)
    } else {
        edges
    }
}

/// Squared distance between two closed triangles that do not intersect: the smallest of the
/// vertex–triangle and edge–edge distances.
pub fn triangle_triangle2(t: &[&V<3>; 3], u: &[&V<3>; 3]) -> f64 {
    let mut best = f64::INFINITY;
    for p in t {
        best = best.min(point_triangle2(p, u[0], u[1], u[2]));
    }
    for p in u {
        best = best.min(point_triangle2(p, t[0], t[1], t[2]));
    }
    for i in 0..3 {
        for j in 0..3 {
            best = best.min(segment_segment2(t[i], t[(i + 1) % 3], u[j], u[(j + 1) % 3]));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_distances() {
        assert_eq!(point_segment2(&[0.0, 1.0], &[-1.0, 0.0], &[1.0, 0.0]), 1.0);
        assert_eq!(
            segment_segment2(
                &[0.0, 0.0, 0.0],
                &[1.0, 0.0, 0.0],
                &[0.5, 1.0, 2.0],
                &[0.5, -1.0, 2.0]
            ),
            4.0
        );
        assert_eq!(
            point_triangle2(
                &[0.2, 0.2, 3.0],
                &[0.0; 3],
                &[1.0, 0.0, 0.0],
                &[0.0, 1.0, 0.0]
            ),
            9.0
        );
        assert_eq!(
            point_triangle2(
                &[2.0, 0.0, 0.0],
                &[0.0; 3],
                &[1.0, 0.0, 0.0],
                &[0.0, 1.0, 0.0]
            ),
            1.0
        );
        assert_eq!(
            segment_segment2_2d(&[0.0, 0.0], &[2.0, 2.0], &[0.0, 2.0], &[2.0, 0.0]),
            0.0
        );
    }
}
