//! Exact geometric predicates and their symbolically perturbed forms.
//!
//! The four classic predicates are evaluated with Shewchuk's adaptive-precision arithmetic (the
//! [`robust`] crate): the sign is always exact for inputs in the supported range (see
//! [`check_coordinate`]). On top of them, [`incircle_sos`] and [`insphere_sos`] never return zero:
//! they decide cocircular (cospherical) ties by *symbolic perturbation* of the lifting map.
//!
//! # Perturbation
//!
//! The Delaunay triangulation is the lower convex hull of the points lifted onto the paraboloid
//! `w = |p|²`. We lift each point `p` to `|p|² + ε^{k(p)}` instead, where `ε` is an infinitesimal and
//! `k(p)` is the rank of `p` in *decreasing lexicographic order* of its coordinates, so the largest
//! point gets the largest lift. Expanding the lifted determinant along the lifting column gives
//!
//! ```text
//! incircle'(p0,p1,p2,p3) = incircle(p0,p1,p2,p3) + Σ_i ε^{k(p_i)} (-1)^i orient2d(p without p_i)
//! insphere'(p0..p4)      = insphere(p0..p4)      + Σ_i ε^{k(p_i)} (-1)^(i+1) orient3d(p without p_i)
//! ```
//!
//! so the sign of a tie is the sign of the first non-zero coefficient, taking points from the
//! lexicographically largest down. Because the perturbation is a genuine (infinitesimal) lifting,
//! all answers are mutually consistent and the perturbed Delaunay triangulation is unique. Because
//! the rank depends on coordinates only (not on input order or vertex ids), the triangulation of a
//! point *set* does not depend on the order the points were given or inserted in: rebuilding from
//! scratch and updating incrementally give the same simplices. The idea is Edelsbrunner and Mücke's
//! *Simulation of Simplicity* (1990), in the form Devillers and Teillaud use for CGAL's Delaunay
//! triangulations ("Perturbations for Delaunay and weighted Delaunay 3D triangulations", 2011).
//!
//! # Conventions
//!
//! * [`orient2d`] is positive when `a, b, c` turn counter-clockwise.
//! * [`orient3d`] is positive when `b - a, c - a, d - a` form a right-handed frame
//!   (`det[b-a, c-a, d-a] > 0`); this is the *positive orientation* of finer's tetrahedra. Note that
//!   this is the opposite sign of Shewchuk's `orient3d`.
//! * [`incircle`] is positive when `d` is inside the circle through counter-clockwise `a, b, c`.
//! * [`insphere`] is positive when `e` is inside the sphere through positively oriented `a, b, c, d`.

use std::cmp::Ordering;

use robust::{Coord, Coord3D};

/// Largest coordinate magnitude for which every predicate here is exact (2^140 ≈ 1.4e42).
pub const MAX_COORDINATE: f64 = (1u128 << 127) as f64 * 8192.0;
/// Smallest non-zero coordinate magnitude for which every predicate here is exact (2^-140).
pub const MIN_COORDINATE: f64 = 1.0 / MAX_COORDINATE;

/// Why a coordinate cannot be used by the exact predicates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateProblem {
    /// NaN or ±∞.
    NotFinite,
    /// Non-zero but so large or so small that intermediate products would over- or underflow.
    OutOfRange,
}

/// Checks that a coordinate is finite and inside the range where the predicates are exact:
/// zero, or a magnitude between [`MIN_COORDINATE`] and [`MAX_COORDINATE`].
///
/// Shewchuk's expansions are exact only without overflow and underflow; the degree-5 insphere
/// determinant of coordinates within this range stays far from both.
pub fn check_coordinate(x: f64) -> Result<(), CoordinateProblem> {
    if !x.is_finite() {
        return Err(CoordinateProblem::NotFinite);
    }
    let m = x.abs();
    if m != 0.0 && !(MIN_COORDINATE..=MAX_COORDINATE).contains(&m) {
        return Err(CoordinateProblem::OutOfRange);
    }
    Ok(())
}

#[inline(always)]
fn c2(p: &[f64; 2]) -> Coord<f64> {
    Coord { x: p[0], y: p[1] }
}

#[inline(always)]
fn c3(p: &[f64; 3]) -> Coord3D<f64> {
    Coord3D {
        x: p[0],
        y: p[1],
        z: p[2],
    }
}

/// Twice the signed area of triangle `a, b, c`, with exact sign: positive when counter-clockwise.
#[inline]
pub fn orient2d(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]) -> f64 {
    robust::orient2d(c2(a), c2(b), c2(c))
}

/// Six times the signed volume of tetrahedron `a, b, c, d`, with exact sign: positive when
/// `det[b-a, c-a, d-a] > 0`.
#[inline]
pub fn orient3d(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> f64 {
    -robust::orient3d(c3(a), c3(b), c3(c), c3(d))
}

/// Exact-sign in-circle test: positive when `d` lies inside the circle through the
/// counter-clockwise triangle `a, b, c`, negative outside, zero on it.
#[inline]
pub fn incircle(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2], d: &[f64; 2]) -> f64 {
    robust::incircle(c2(a), c2(b), c2(c), c2(d))
}

/// Exact-sign in-sphere test: positive when `e` lies inside the sphere through the positively
/// oriented tetrahedron `a, b, c, d`, negative outside, zero on it.
#[inline]
pub fn insphere(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3], e: &[f64; 3]) -> f64 {
    -robust::insphere(c3(a), c3(b), c3(c), c3(d), c3(e))
}

/// Lexicographic comparison of two points by coordinates (x, then y, then z).
///
/// This is the order that ranks points for symbolic perturbation. Coordinates are assumed finite.
#[inline]
pub fn lex_cmp<const D: usize>(a: &[f64; D], b: &[f64; D]) -> Ordering {
    for k in 0..D {
        match a[k].partial_cmp(&b[k]) {
            Some(Ordering::Equal) | None => continue,
            Some(o) => return o,
        }
    }
    Ordering::Equal
}

/// Sign of a float as -1, 0 or 1.
#[inline(always)]
pub fn sign(x: f64) -> i8 {
    if x > 0.0 {
        1
    } else if x < 0.0 {
        -1
    } else {
        0
    }
}

/// Positions `0..N` sorted so that the lexicographically largest point comes first.
#[inline]
fn perturbation_order<const D: usize, const N: usize>(p: &[&[f64; D]; N]) -> [usize; N] {
    let mut order: [usize; N] = std::array::from_fn(|i| i);
    // Insertion sort: N is 4 or 5.
    for i in 1..N {
        let mut j = i;
        while j > 0 && lex_cmp(p[order[j - 1]], p[order[j]]) == Ordering::Less {
            order.swap(j - 1, j);
            j -= 1;
        }
    }
    order
}

/// The in-circle test under symbolic perturbation: `1` if `d` is inside the circle through the
/// counter-clockwise triangle `a, b, c`, `-1` if outside. Never `0` unless all four points are
/// collinear (which cannot happen when `a, b, c` is a proper triangle) or two are equal.
pub fn incircle_sos(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2], d: &[f64; 2]) -> i8 {
    let s = match incircle_filtered(a, b, c, d) {
        Some(s) => s,
        None => sign(incircle(a, b, c, d)),
    };
    if s != 0 {
        return s;
    }
    incircle_tie_break(&[a, b, c, d])
}

/// Shewchuk's first-stage in-circle filter, plus an exact answer for small integer coordinates:
/// when all coordinate differences are integers below 2^26 and the permanent (the determinant
/// with absolute values) is at most 2^53, every product and sum is an integer that `f64`
/// represents exactly, so the computed determinant *is* the determinant. This decides integer
/// grids, where nearly every quadruple is cocircular, without the adaptive stages.
/// `None` when neither applies.
#[inline]
fn incircle_filtered(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2], d: &[f64; 2]) -> Option<i8> {
    let (adx, ady) = (a[0] - d[0], a[1] - d[1]);
    let (bdx, bdy) = (b[0] - d[0], b[1] - d[1]);
    let (cdx, cdy) = (c[0] - d[0], c[1] - d[1]);
    let (bdxcdy, cdxbdy) = (bdx * cdy, cdx * bdy);
    let alift = adx * adx + ady * ady;
    let (cdxady, adxcdy) = (cdx * ady, adx * cdy);
    let blift = bdx * bdx + bdy * bdy;
    let (adxbdy, bdxady) = (adx * bdy, bdx * ady);
    let clift = cdx * cdx + cdy * cdy;
    let det = alift * (bdxcdy - cdxbdy) + blift * (cdxady - adxcdy) + clift * (adxbdy - bdxady);
    let permanent = (bdxcdy.abs() + cdxbdy.abs()) * alift
        + (cdxady.abs() + adxcdy.abs()) * blift
        + (adxbdy.abs() + bdxady.abs()) * clift;
    // Shewchuk's bound for this evaluation order: (10 + 96ε) ε · permanent.
    const EPS: f64 = f64::EPSILON / 2.0;
    const ERRBOUND_A: f64 = (10.0 + 96.0 * EPS) * EPS;
    let bound = ERRBOUND_A * permanent;
    if det > bound || -det > bound {
        return Some(sign(det));
    }
    const LIMIT: f64 = (1u64 << 26) as f64;
    let small_int = |x: f64| x.abs() < LIMIT && x == x.trunc();
    let coords_int = [a, b, c, d]
        .iter()
        .all(|p| p[0] == p[0].trunc() && p[1] == p[1].trunc());
    if coords_int
        && [adx, ady, bdx, bdy, cdx, cdy].into_iter().all(small_int)
        && permanent <= (1u64 << 53) as f64
    {
        return Some(sign(det));
    }
    None
}

/// The perturbation term of [`incircle_sos`] alone: the sign the perturbed lifting gives to four
/// cocircular points `p[0..3]` (`p[3]` being the query).
pub fn incircle_tie_break(p: &[&[f64; 2]; 4]) -> i8 {
    for i in perturbation_order(p) {
        let others: [usize; 3] = match i {
            0 => [1, 2, 3],
            1 => [0, 2, 3],
            2 => [0, 1, 3],
            _ => [0, 1, 2],
        };
        let o = sign(orient2d(p[others[0]], p[others[1]], p[others[2]]));
        if o != 0 {
            return if i % 2 == 0 { o } else { -o };
        }
    }
    0
}

/// The in-sphere test under symbolic perturbation: `1` if `e` is inside the sphere through the
/// positively oriented tetrahedron `a, b, c, d`, `-1` if outside. Never `0` unless all five points
/// are coplanar (impossible when `a, b, c, d` is a proper tetrahedron) or two are equal.
pub fn insphere_sos(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3], e: &[f64; 3]) -> i8 {
    let s = sign(insphere(a, b, c, d, e));
    if s != 0 {
        return s;
    }
    insphere_tie_break(&[a, b, c, d, e])
}

/// The perturbation term of [`insphere_sos`] alone, for five cospherical points (`p[4]` the query).
pub fn insphere_tie_break(p: &[&[f64; 3]; 5]) -> i8 {
    for i in perturbation_order(p) {
        let mut others = [0usize; 4];
        let mut k = 0;
        for j in 0..5 {
            if j != i {
                others[k] = j;
                k += 1;
            }
        }
        let o = sign(orient3d(
            p[others[0]],
            p[others[1]],
            p[others[2]],
            p[others[3]],
        ));
        if o != 0 {
            // Coefficient (-1)^(i+1) orient3d(others).
            return if i % 2 == 1 { o } else { -o };
        }
    }
    0
}

/// Orientation of `a, b, c` inside a plane, seen from the side the normal `n` points to:
/// positive when counter-clockwise. Exact; `n` only selects the projection and may be inexact as
/// long as it is not parallel to the plane.
///
/// Used for the in-plane tests on the hull of a 3D triangulation.
pub fn orient_in_plane(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], axis: usize, flip: bool) -> i8 {
    let (u, v) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let s = sign(orient2d(&[a[u], a[v]], &[b[u], b[v]], &[c[u], c[v]]));
    if flip { -s } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::{exact_incircle, exact_insphere, exact_orient2d, exact_orient3d};

    #[test]
    fn conventions() {
        let a = [0.0, 0.0];
        let b = [1.0, 0.0];
        let c = [0.0, 1.0];
        assert!(orient2d(&a, &b, &c) > 0.0);
        assert!(incircle(&a, &b, &c, &[0.3, 0.3]) > 0.0);
        assert!(incircle(&a, &b, &c, &[3.0, 3.0]) < 0.0);
        let a = [0.0, 0.0, 0.0];
        let b = [1.0, 0.0, 0.0];
        let c = [0.0, 1.0, 0.0];
        let d = [0.0, 0.0, 1.0];
        assert!(orient3d(&a, &b, &c, &d) > 0.0);
        assert!(insphere(&a, &b, &c, &d, &[0.2, 0.2, 0.2]) > 0.0);
        assert!(insphere(&a, &b, &c, &d, &[2.0, 2.0, 2.0]) < 0.0);
    }

    #[test]
    fn matches_exact_on_near_degenerate_inputs() {
        // Points nudged by one ulp around a degenerate configuration: float evaluation gets these
        // wrong, the adaptive predicates must not.
        let base = [0.5, 0.5];
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 33) % 7) as i64 - 3
        };
        for _ in 0..2000 {
            let nudge = |x: f64, k: i64| {
                let mut y = x;
                for _ in 0..k.abs() {
                    y = if k > 0 { y.next_up() } else { y.next_down() };
                }
                y
            };
            let a = [nudge(base[0], next()), nudge(base[1], next())];
            let b = [nudge(12.0, next()), nudge(12.0, next())];
            let c = [nudge(24.0, next()), nudge(24.0, next())];
            let d = [nudge(1.0, next()), nudge(23.5, next())];
            assert_eq!(sign(orient2d(&a, &b, &c)), exact_orient2d(&a, &b, &c));
            assert_eq!(
                sign(incircle(&a, &b, &d, &c)),
                exact_incircle(&a, &b, &d, &c)
            );
            let a3 = [a[0], a[1], nudge(0.5, next())];
            let b3 = [b[0], b[1], nudge(12.0, next())];
            let c3 = [c[0], c[1], nudge(24.0, next())];
            let d3 = [nudge(1.0, next()), nudge(23.5, next()), nudge(3.0, next())];
            let e3 = [nudge(7.0, next()), nudge(1.0, next()), nudge(3.0, next())];
            assert_eq!(
                sign(orient3d(&a3, &b3, &c3, &d3)),
                exact_orient3d(&a3, &b3, &c3, &d3)
            );
            assert_eq!(
                sign(insphere(&a3, &b3, &d3, &e3, &c3)),
                exact_insphere(&a3, &b3, &d3, &e3, &c3)
            );
        }
    }

    #[test]
    fn filtered_incircle_matches_exact_on_integers_and_near_ties() {
        let mut seed = 17u64;
        let mut next = |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 20) % m
        };
        let mut decided = 0;
        for case in 0..20_000 {
            // Small grids (many cocircular quadruples), then larger integers near the limits of
            // the exact fast path, then integers offset by a half (not integral).
            let (range, offset) = match case % 4 {
                0 => (5, 0.0),
                1 => (1 << 13, 0.0),
                2 => (1 << 27, -((1u64 << 26) as f64)),
                _ => (9, 0.5),
            };
            let mut p = [[0.0; 2]; 4];
            for q in &mut p {
                *q = [next(range) as f64 + offset, next(range) as f64 + offset];
            }
            let exact = exact_incircle(&p[0], &p[1], &p[2], &p[3]);
            if let Some(s) = incircle_filtered(&p[0], &p[1], &p[2], &p[3]) {
                assert_eq!(s, exact, "{p:?}");
                decided += 1;
            }
            assert_eq!(sign(incircle(&p[0], &p[1], &p[2], &p[3])), exact, "{p:?}");
        }
        assert!(decided > 10_000, "{decided}");
    }

    #[test]
    fn perturbation_breaks_every_tie_consistently() {
        // Four cocircular points of the unit square: exactly one of the two diagonals is Delaunay
        // under perturbation, so for each triangle the fourth point is outside exactly once.
        let p = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        assert_eq!(incircle(&p[0], &p[1], &p[2], &p[3]), 0.0);
        let split_02 = incircle_sos(&p[0], &p[1], &p[2], &p[3]) < 0
            && incircle_sos(&p[0], &p[2], &p[3], &p[1]) < 0;
        let split_13 = incircle_sos(&p[0], &p[1], &p[3], &p[2]) < 0
            && incircle_sos(&p[1], &p[2], &p[3], &p[0]) < 0;
        assert!(split_02 ^ split_13);
        // Cyclic rotations of the triangle do not change the answer.
        for t in [[0, 1, 2, 3], [1, 2, 0, 3], [2, 0, 1, 3]] {
            assert_eq!(
                incircle_sos(&p[t[0]], &p[t[1]], &p[t[2]], &p[t[3]]),
                incircle_sos(&p[0], &p[1], &p[2], &p[3])
            );
        }
    }

    #[test]
    fn perturbation_matches_an_explicit_tiny_lift() {
        use crate::exact::exact_incircle_lifted;
        // Cocircular integer points: compare the symbolic answer with an explicit lift
        // |p|² + δ^(k+1), k the descending-lexicographic rank, for a small rational δ.
        let circle = [
            [5.0, 0.0],
            [3.0, 4.0],
            [0.0, 5.0],
            [-3.0, 4.0],
            [-5.0, 0.0],
            [-4.0, -3.0],
            [0.0, -5.0],
            [4.0, -3.0],
        ];
        for i in 0..8 {
            for j in 0..8 {
                for k in 0..8 {
                    for l in 0..8 {
                        let (a, b, c, d) = (&circle[i], &circle[j], &circle[k], &circle[l]);
                        if [i, j, k].contains(&l) || i == j || j == k || i == k {
                            continue;
                        }
                        if orient2d(a, b, c) <= 0.0 {
                            continue;
                        }
                        assert_eq!(
                            incircle_sos(a, b, c, d),
                            exact_incircle_lifted(&[a, b, c, d]),
                            "{a:?} {b:?} {c:?} {d:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn insphere_perturbation_matches_an_explicit_tiny_lift() {
        use crate::exact::exact_insphere_lifted;
        // The eight corners of a cube are cospherical.
        let mut cube = Vec::new();
        for x in [0.0, 1.0] {
            for y in [0.0, 1.0] {
                for z in [0.0, 1.0] {
                    cube.push([x, y, z]);
                }
            }
        }
        let mut checked = 0;
        for a in 0..8 {
            for b in 0..8 {
                for c in 0..8 {
                    for d in 0..8 {
                        for e in 0..8 {
                            let ids = [a, b, c, d, e];
                            let distinct = (0..5).all(|i| (0..i).all(|j| ids[i] != ids[j]));
                            if !distinct {
                                continue;
                            }
                            let (pa, pb, pc, pd, pe) =
                                (&cube[a], &cube[b], &cube[c], &cube[d], &cube[e]);
                            if orient3d(pa, pb, pc, pd) <= 0.0 {
                                continue;
                            }
                            assert_eq!(
                                insphere_sos(pa, pb, pc, pd, pe),
                                exact_insphere_lifted(&[pa, pb, pc, pd, pe])
                            );
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert!(checked > 1000);
    }

    #[test]
    fn coordinate_range() {
        assert!(check_coordinate(0.0).is_ok());
        assert!(check_coordinate(-0.0).is_ok());
        assert!(check_coordinate(1e30).is_ok());
        assert_eq!(
            check_coordinate(f64::NAN),
            Err(CoordinateProblem::NotFinite)
        );
        assert_eq!(
            check_coordinate(f64::INFINITY),
            Err(CoordinateProblem::NotFinite)
        );
        assert_eq!(check_coordinate(1e300), Err(CoordinateProblem::OutOfRange));
        assert_eq!(check_coordinate(1e-300), Err(CoordinateProblem::OutOfRange));
        assert_eq!(MAX_COORDINATE, 2f64.powi(140));
        assert_eq!(MIN_COORDINATE, 2f64.powi(-140));
    }
}
