//! Semi-static floating-point filters for the 3D predicates on the hot path of insertion.
//!
//! [`crate::predicates`] is exact for every input, but Shewchuk's adaptive predicates compute a
//! *permanent* beside every determinant to bound the rounding error. These filters bound it
//! instead from the largest coordinate difference per axis (as CGAL's static filters do, Meyer
//! and Pion, "FPG: a code generator for fast and certified geometric predicates", 2008), which
//! costs a few comparisons. When the floating-point value is too close to zero to be sure of its
//! sign they fall back to the exact predicates, so their answers are always exact.
//!
//! # Error bounds
//!
//! With `u = 2^-53` and inputs `x` exact, a `+ − ×` expression evaluated in floating point in
//! which every path from an input to the result passes through at most `k` roundings satisfies
//! `|fl(E) − E| ≤ γ_k · Ê`, `γ_k = k u / (1 − k u)`, where `Ê` is the same expression with every
//! input replaced by its absolute value and every `−` by `+` (Higham, *Accuracy and Stability of
//! Numerical Algorithms*, §3.1). Our inputs are the coordinate differences against one point,
//! themselves rounded once (a relative error `u` on each of the `d` factors of a degree-`d`
//! monomial, adding `γ_d`).
//!
//! * orient3d: degree 3, 5 roundings after the differences, `Ê ≤ 6 Mx My Mz`, so the error is at
//!   most `γ_8 · 6 Mx My Mz < 64 u Mx My Mz`.
//! * insphere: degree 5, 8 roundings after the differences, `Ê ≤ 4 (Mx² + My² + Mz²) · 6 Mx My
//!   Mz`, so the error is at most `γ_13 · 24 (…) < 400 u Mx My Mz (Mx² + My² + Mz²)`.
//!
//! `M*` are the largest absolute differences per axis. The margins (64 against 48, 400 against
//! 312) cover the rounding of the bound itself. Coordinates allowed by
//! [`crate::predicates::check_coordinate`] keep every product here far from underflow and
//! overflow, which the analysis needs.

use crate::predicates;

const U: f64 = 1.0 / 9_007_199_254_740_992.0; // 2^-53

/// `max` for finite numbers (one instruction, unlike [`f64::max`] with its NaN rules).
#[inline(always)]
fn max(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}

/// Largest absolute value of four finite numbers.
#[inline(always)]
fn max_abs4(a: f64, b: f64, c: f64, d: f64) -> f64 {
    max(max(a.abs(), b.abs()), max(c.abs(), d.abs()))
}

/// Largest absolute value of three finite numbers.
#[inline(always)]
fn max_abs3(a: f64, b: f64, c: f64) -> f64 {
    max(max(a.abs(), b.abs()), c.abs())
}
const ORIENT_BOUND: f64 = 64.0 * U;
const INSPHERE_BOUND: f64 = 400.0 * U;

/// Exact sign of [`predicates::orient3d`] (positive when `det[b-a, c-a, d-a] > 0`).
#[inline(always)]
pub(crate) fn orient3d_sign(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> i8 {
    let (bx, by, bz) = (b[0] - a[0], b[1] - a[1], b[2] - a[2]);
    let (cx, cy, cz) = (c[0] - a[0], c[1] - a[1], c[2] - a[2]);
    let (dx, dy, dz) = (d[0] - a[0], d[1] - a[1], d[2] - a[2]);
    let det = bx * (cy * dz - cz * dy) - by * (cx * dz - cz * dx) + bz * (cx * dy - cy * dx);
    let mx = max_abs3(bx, cx, dx);
    let my = max_abs3(by, cy, dy);
    let mz = max_abs3(bz, cz, dz);
    let eps = ORIENT_BOUND * mx * my * mz;
    if det > eps {
        1
    } else if det < -eps {
        -1
    } else {
        orient3d_exact(a, b, c, d, det)
    }
}

/// Exact sign of orient3d, given its floating-point value `approx` computed as in
/// [`orient3d_sign`]. When the coordinate differences are exact and small dyadic numbers
/// (integer grids and the like, where ties are common), that value is exact if they span at most
/// [`ORIENT_FLOAT_BITS`] bits (every intermediate is then an integer below 2^53 times one power of
/// two), and `i128` arithmetic is exact up to [`ORIENT_BITS`]; otherwise Shewchuk's adaptive
/// predicate decides.
#[inline(never)]
fn orient3d_exact(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3], approx: f64) -> i8 {
    let diffs = [b, c, d].map(|p| [p[0] - a[0], p[1] - a[1], p[2] - a[2]]);
    let exact = [b, c, d]
        .iter()
        .zip(&diffs)
        .all(|(p, q)| (0..3).all(|k| diff_is_exact(p[k], a[k], q[k])));
    if exact && let Some((v, span)) = small_dyadic::<9, ORIENT_BITS>(diffs.as_flattened()) {
        if span <= ORIENT_FLOAT_BITS {
            return predicates::sign(approx);
        }
        let [bx, by, bz, cx, cy, cz, dx, dy, dz] = v.map(i128::from);
        let det = bx * (cy * dz - cz * dy) - by * (cx * dz - cz * dx) + bz * (cx * dy - cy * dx);
        return det.signum() as i8;
    }
    predicates::sign(predicates::orient3d(a, b, c, d))
}

/// Largest span in bits of the scaled differences for the `i128` orient3d (degree 3).
const ORIENT_BITS: i32 = 40;
/// Largest span for which the floating-point orient3d is exact: `3 · 16 + log2(6) < 53`.
const ORIENT_FLOAT_BITS: i32 = 16;
/// Largest span for which the floating-point insphere is exact: `5 · 9 + log2(72) < 53`.
const INSPHERE_FLOAT_BITS: i32 = 9;
/// Largest span in bits of the scaled differences for the `i128` insphere (degree 5: products
/// stay below 2^110 and sums of them below 2^117).
const INSPHERE_BITS: i32 = 22;

/// Whether `d = fl(a - b)` is exactly `a - b` (Knuth's two-difference error term is zero).
#[inline(always)]
fn diff_is_exact(a: f64, b: f64, d: f64) -> bool {
    let bv = a - d;
    let av = d + bv;
    let br = bv - b;
    let ar = a - av;
    ar + br == 0.0
}

/// The numbers as integers `n_i` with `x_i = n_i 2^L` for one `L`, if all of them fit in
/// `BITS` bits that way (subnormals are declined), with the number of bits they span.
#[inline]
fn small_dyadic<const N: usize, const BITS: i32>(x: &[f64]) -> Option<([i64; N], i32)> {
    let mut parts = [(0i64, 0i32); N];
    let mut low = i32::MAX;
    let mut high = i32::MIN;
    for (slot, &v) in parts.iter_mut().zip(x) {
        if v == 0.0 {
            continue;
        }
        let bits = v.to_bits();
        let e = ((bits >> 52) & 0x7ff) as i32;
        if e == 0 {
            return None;
        }
        let m = (bits & 0x000f_ffff_ffff_ffff) | 0x0010_0000_0000_0000;
        let tz = m.trailing_zeros() as i32;
        let lo = e - 1075 + tz;
        low = low.min(lo);
        high = high.max(e - 1075 + 53);
        let signed = if bits >> 63 == 0 {
            (m >> tz) as i64
        } else {
            -((m >> tz) as i64)
        };
        *slot = (signed, lo);
    }
    if low == i32::MAX {
        return Some(([0; N], 0));
    }
    if high - low > BITS {
        return None;
    }
    Some((
        parts.map(|(m, lo)| if m == 0 { 0 } else { m << (lo - low) }),
        high - low,
    ))
}

/// Exact sign of [`predicates::insphere`] (positive when `e` is inside the sphere through the
/// positively oriented `a, b, c, d`), or `0` on the sphere.
#[inline(always)]
pub(crate) fn insphere_sign(
    a: &[f64; 3],
    b: &[f64; 3],
    c: &[f64; 3],
    d: &[f64; 3],
    e: &[f64; 3],
) -> i8 {
    let (ax, ay, az) = (a[0] - e[0], a[1] - e[1], a[2] - e[2]);
    let (bx, by, bz) = (b[0] - e[0], b[1] - e[1], b[2] - e[2]);
    let (cx, cy, cz) = (c[0] - e[0], c[1] - e[1], c[2] - e[2]);
    let (dx, dy, dz) = (d[0] - e[0], d[1] - e[1], d[2] - e[2]);
    // 2×2 minors in (x, y).
    let ab = ax * by - bx * ay;
    let ac = ax * cy - cx * ay;
    let ad = ax * dy - dx * ay;
    let bc = bx * cy - cx * by;
    let bd = bx * dy - dx * by;
    let cd = cx * dy - dx * cy;
    // 3×3 determinants of three rows [x, y, z], expanded along z.
    let m_a = bz * cd - cz * bd + dz * bc; // det(b, c, d)
    let m_b = az * cd - cz * ad + dz * ac; // det(a, c, d)
    let m_c = az * bd - bz * ad + dz * ab; // det(a, b, d)
    let m_d = az * bc - bz * ac + cz * ab; // det(a, b, c)
    let wa = ax * ax + ay * ay + az * az;
    let wb = bx * bx + by * by + bz * bz;
    let wc = cx * cx + cy * cy + cz * cz;
    let wd = dx * dx + dy * dy + dz * dz;
    // Minus the 4×4 determinant of rows [x, y, z, w] (finer's orientation is Shewchuk's negated).
    let det = (wa * m_a - wb * m_b) + (wc * m_c - wd * m_d);
    let mx = max_abs4(ax, bx, cx, dx);
    let my = max_abs4(ay, by, cy, dy);
    let mz = max_abs4(az, bz, cz, dz);
    let eps = INSPHERE_BOUND * mx * my * mz * (mx * mx + my * my + mz * mz);
    if det > eps {
        1
    } else if det < -eps {
        -1
    } else {
        insphere_exact(a, b, c, d, e, det)
    }
}

/// Exact sign of insphere, given its floating-point value, as [`orient3d_exact`].
#[inline(never)]
fn insphere_exact(
    a: &[f64; 3],
    b: &[f64; 3],
    c: &[f64; 3],
    d: &[f64; 3],
    e: &[f64; 3],
    approx: f64,
) -> i8 {
    let diffs = [a, b, c, d].map(|p| [p[0] - e[0], p[1] - e[1], p[2] - e[2]]);
    let exact = [a, b, c, d]
        .iter()
        .zip(&diffs)
        .all(|(p, q)| (0..3).all(|k| diff_is_exact(p[k], e[k], q[k])));
    if exact && let Some((v, span)) = small_dyadic::<12, INSPHERE_BITS>(diffs.as_flattened()) {
        if span <= INSPHERE_FLOAT_BITS {
            return predicates::sign(approx);
        }
        let [ax, ay, az, bx, by, bz, cx, cy, cz, dx, dy, dz] = v.map(i128::from);
        let ab = ax * by - bx * ay;
        let ac = ax * cy - cx * ay;
        let ad = ax * dy - dx * ay;
        let bc = bx * cy - cx * by;
        let bd = bx * dy - dx * by;
        let cd = cx * dy - dx * cy;
        let m_a = bz * cd - cz * bd + dz * bc;
        let m_b = az * cd - cz * ad + dz * ac;
        let m_c = az * bd - bz * ad + dz * ab;
        let m_d = az * bc - bz * ac + cz * ab;
        let wa = ax * ax + ay * ay + az * az;
        let wb = bx * bx + by * by + bz * bz;
        let wc = cx * cx + cy * cy + cz * cz;
        let wd = dx * dx + dy * dy + dz * dz;
        let det = (wa * m_a - wb * m_b) + (wc * m_c - wd * m_d);
        return det.signum() as i8;
    }
    predicates::sign(predicates::insphere(a, b, c, d, e))
}

/// [`predicates::insphere_sos`] with the filter in front: never `0` for a proper tetrahedron.
#[inline(always)]
pub(crate) fn insphere_sos(
    a: &[f64; 3],
    b: &[f64; 3],
    c: &[f64; 3],
    d: &[f64; 3],
    e: &[f64; 3],
) -> i8 {
    let s = insphere_sign(a, b, c, d, e);
    if s != 0 {
        return s;
    }
    insphere_tie_break(&[a, b, c, d, e])
}

/// [`predicates::insphere_tie_break`] with the filtered orientation: the sign of the first
/// non-zero coefficient `(-1)^(i+1) orient3d(p without p_i)`, points taken in decreasing
/// lexicographic order.
#[inline(never)]
fn insphere_tie_break(p: &[&[f64; 3]; 5]) -> i8 {
    let mut order = [0usize, 1, 2, 3, 4];
    order.sort_unstable_by(|&x, &y| predicates::lex_cmp(p[y], p[x]));
    for i in order {
        let mut others = [p[0]; 4];
        let mut k = 0;
        for (j, q) in p.iter().enumerate() {
            if j != i {
                others[k] = q;
                k += 1;
            }
        }
        let o = orient3d_sign(others[0], others[1], others[2], others[3]);
        if o != 0 {
            return if i % 2 == 1 { o } else { -o };
        }
    }
    0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::{exact_insphere, exact_orient3d};
    use crate::order::SplitMix64;

    fn unit(rng: &mut SplitMix64) -> f64 {
        (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn nudge(x: f64, k: i64) -> f64 {
        let mut y = x;
        for _ in 0..k.unsigned_abs() {
            y = if k > 0 { y.next_up() } else { y.next_down() };
        }
        y
    }

    #[test]
    fn integer_paths_match_exact_on_lattice_points() {
        // Small integer and dyadic coordinates, where nearly every test is a tie or close to
        // one. Spans of a few bits take the exact floating-point path, spans of 10 to 22 bits
        // the i128 path, offsets that make differences inexact or wide the adaptive path.
        let mut rng = SplitMix64::new(5);
        let mut ties = 0;
        for round in 0..40_000 {
            let scale = [1.0, 0.125, 1024.0, 3.0, 4099.0, 65537.0][round % 6];
            let offset = [0.0, 0.5, 1e9, 2f64.powi(60)][(round / 6) % 4];
            let mut p: [[f64; 3]; 5] = std::array::from_fn(|_| {
                std::array::from_fn(|_| (rng.next_u64() % 4) as f64 * scale + offset)
            });
            if round % 7 == 0 {
                // Five corners of a cube: cospherical.
                let corners = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]];
                for (q, c) in p.iter_mut().zip(corners) {
                    *q = c.map(|x| x as f64 * scale + offset);
                }
            }
            let [a, b, c, d, e] = &p;
            let s = exact_insphere(a, b, c, d, e);
            assert_eq!(
                orient3d_sign(a, b, c, d),
                exact_orient3d(a, b, c, d),
                "{p:?}"
            );
            assert_eq!(insphere_sign(a, b, c, d, e), s, "{p:?}");
            assert_eq!(insphere_sign(b, a, c, d, e), -s, "{p:?}");
            assert_eq!(
                insphere_tie_break(&[a, b, c, d, e]),
                predicates::insphere_tie_break(&[a, b, c, d, e])
            );
            ties += usize::from(s == 0);
        }
        assert!(ties > 5_000, "{ties}");
    }

    #[test]
    fn small_dyadic_scales_exactly() {
        // 2^-20 sets the scale, 5 < 2^3 the top: a span of 23 bits.
        let y = [0.0, 0.75, -3.0, 2f64.powi(-20), 5.0];
        let (w, span) = small_dyadic::<5, 23>(&y).unwrap();
        assert_eq!(span, 23);
        for (xi, wi) in y.iter().zip(w) {
            assert_eq!(wi as f64 * 2f64.powi(-20), *xi);
        }
        assert_eq!(small_dyadic::<5, 22>(&y), None);
        // 1.5e-5 has a long mantissa.
        assert_eq!(small_dyadic::<2, 40>(&[1.0, 1.5e-5]), None);
        assert_eq!(small_dyadic::<2, 40>(&[0.0, -0.0]), Some(([0, 0], 0)));
        assert!(!diff_is_exact(1.0, 1e-30, 1.0 - 1e-30));
        assert!(diff_is_exact(3.0, 1.0, 2.0));
    }

    #[test]
    fn filters_match_exact_on_random_and_near_degenerate_inputs() {
        let mut rng = SplitMix64::new(11);
        for round in 0..20_000 {
            let scale = [1.0, 1e-30, 1e30, 3.0e7][round % 4];
            let offset = [0.0, 1.0, -1e5, 0.5][(round / 4) % 4];
            let mut p: [[f64; 3]; 5] = std::array::from_fn(|_| {
                [unit(&mut rng), unit(&mut rng), unit(&mut rng)].map(|x| x * scale + offset)
            });
            if round % 3 == 0 {
                // Put d (and e) on the plane / sphere of the others, up to rounding, then nudge.
                let (a, b, c) = (p[0], p[1], p[2]);
                p[3] = std::array::from_fn(|k| a[k] + (b[k] - a[k]) + (c[k] - a[k]));
                p[4] = p[(round / 3) % 4];
                for x in p[4].iter_mut() {
                    let j = (rng.next_u64() % 5) as i64 - 2;
                    *x = nudge(*x, j);
                }
            }
            if round % 5 == 0 {
                // Exactly cospherical: cube corners scaled.
                let s = scale;
                p = [
                    [0.0, 0.0, 0.0],
                    [s, 0.0, 0.0],
                    [0.0, s, 0.0],
                    [0.0, 0.0, s],
                    [s, s, s],
                ];
                for q in &mut p {
                    for x in q.iter_mut() {
                        *x += offset;
                    }
                }
            }
            let [a, b, c, d, e] = &p;
            assert_eq!(
                orient3d_sign(a, b, c, d),
                exact_orient3d(a, b, c, d),
                "{p:?}"
            );
            assert_eq!(
                insphere_sign(a, b, c, d, e),
                exact_insphere(a, b, c, d, e),
                "{p:?}"
            );
            assert_eq!(
                insphere_sign(b, a, c, d, e),
                exact_insphere(b, a, c, d, e),
                "{p:?}"
            );
        }
    }
}
