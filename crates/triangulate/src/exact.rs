//! Reference predicates in exact big-integer arithmetic.
//!
//! Slow and simple: every double is an integer multiple of a power of two, so a set of doubles
//! scaled by a common power of two is a set of integers, and the sign of a homogeneous determinant
//! of scaled integers is the sign of the original. These functions exist to *check* the fast
//! adaptive predicates of [`crate::predicates`] (in tests, fuzzing and
//! [`crate::Triangulation2::validate`]), not to be used on hot paths.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// Splits a finite double into `(mantissa, exponent)` with `x = mantissa * 2^exponent`.
fn decompose(x: f64) -> (i64, i32) {
    if x == 0.0 {
        return (0, 0);
    }
    let bits = x.to_bits();
    let sign: i64 = if bits >> 63 == 0 { 1 } else { -1 };
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & 0x000f_ffff_ffff_ffff;
    let (mantissa, exponent) = if exponent == 0 {
        (fraction, -1074)
    } else {
        (fraction | 0x0010_0000_0000_0000, exponent - 1075)
    };
    (sign * mantissa as i64, exponent)
}

/// Converts doubles to big integers sharing one scale factor `2^-min_exponent`.
fn scaled(values: &[f64]) -> Vec<BigInt> {
    let parts: Vec<(i64, i32)> = values.iter().map(|&x| decompose(x)).collect();
    let min_exp = parts
        .iter()
        .filter(|(m, _)| *m != 0)
        .map(|&(_, e)| e)
        .min()
        .unwrap_or(0);
    parts
        .iter()
        .map(|&(m, e)| BigInt::from(m) << ((e - min_exp) as usize))
        .collect()
}

fn sign_of(x: &BigInt) -> i8 {
    if x.is_positive() {
        1
    } else if x.is_negative() {
        -1
    } else {
        0
    }
}

fn det3(m: &[[BigInt; 3]; 3]) -> BigInt {
    &m[0][0] * (&m[1][1] * &m[2][2] - &m[1][2] * &m[2][1])
        - &m[0][1] * (&m[1][0] * &m[2][2] - &m[1][2] * &m[2][0])
        + &m[0][2] * (&m[1][0] * &m[2][1] - &m[1][1] * &m[2][0])
}

fn det4(m: &[[BigInt; 4]; 4]) -> BigInt {
    let mut total = BigInt::zero();
    for col in 0..4 {
        let minor: [[BigInt; 3]; 3] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                let cc = if c < col { c } else { c + 1 };
                m[r + 1][cc].clone()
            })
        });
        let term = &m[0][col] * det3(&minor);
        if col % 2 == 0 {
            total += term;
        } else {
            total -= term;
        }
    }
    total
}

/// Exact sign of [`crate::predicates::orient2d`].
pub fn exact_orient2d(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]) -> i8 {
    let v = scaled(&[a[0], a[1], b[0], b[1], c[0], c[1]]);
    let (ax, ay, bx, by, cx, cy) = (&v[0], &v[1], &v[2], &v[3], &v[4], &v[5]);
    sign_of(&((bx - ax) * (cy - ay) - (by - ay) * (cx - ax)))
}

/// Exact sign of [`crate::predicates::orient3d`] (positive for a right-handed `b-a, c-a, d-a`).
pub fn exact_orient3d(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> i8 {
    let v = scaled(&[
        a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2], d[0], d[1], d[2],
    ]);
    let m: [[BigInt; 3]; 3] =
        std::array::from_fn(|r| std::array::from_fn(|k| &v[3 * (r + 1) + k] - &v[k]));
    sign_of(&det3(&m))
}

/// Exact sign of [`crate::predicates::incircle`].
pub fn exact_incircle(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2], d: &[f64; 2]) -> i8 {
    let v = scaled(&[a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]]);
    let m: [[BigInt; 3]; 3] = std::array::from_fn(|r| {
        let x = &v[2 * r] - &v[6];
        let y = &v[2 * r + 1] - &v[7];
        let w = &x * &x + &y * &y;
        [x, y, w]
    });
    sign_of(&det3(&m))
}

/// Exact sign of [`crate::predicates::insphere`] (positive inside, for a positive tetrahedron).
pub fn exact_insphere(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3], e: &[f64; 3]) -> i8 {
    let pts = [a, b, c, d, e];
    let flat: Vec<f64> = pts.iter().flat_map(|p| p.iter().copied()).collect();
    let v = scaled(&flat);
    let m: [[BigInt; 4]; 4] = std::array::from_fn(|r| {
        let x = &v[3 * r] - &v[12];
        let y = &v[3 * r + 1] - &v[13];
        let z = &v[3 * r + 2] - &v[14];
        let w = &x * &x + &y * &y + &z * &z;
        [x, y, z, w]
    });
    // det[[p - e, |p - e|²]] is positive inside for Shewchuk's orientation, which is ours negated.
    -sign_of(&det4(&m))
}

/// Whether the three lines through `(p[0], p[1])`, `(p[2], p[3])` and `(p[4], p[5])` pass through
/// one point (or are all parallel), decided exactly.
pub fn exact_lines_concurrent(p: &[[f64; 2]; 6]) -> bool {
    let flat: Vec<f64> = p.iter().flat_map(|q| q.iter().copied()).collect();
    let v = scaled(&flat);
    // Line through (x1, y1), (x2, y2): (y1 - y2) x + (x2 - x1) y + (x1 y2 - x2 y1) = 0.
    let m: [[BigInt; 3]; 3] = std::array::from_fn(|i| {
        let (x1, y1, x2, y2) = (&v[4 * i], &v[4 * i + 1], &v[4 * i + 2], &v[4 * i + 3]);
        [y1 - y2, x2 - x1, x1 * y2 - x2 * y1]
    });
    det3(&m).is_zero()
}

fn rational(x: f64) -> BigRational {
    BigRational::from_float(x).unwrap_or_else(BigRational::zero)
}

fn rank_descending<const D: usize>(p: &[&[f64; D]]) -> Vec<usize> {
    // rank[i] = number of points lexicographically larger than p[i]
    (0..p.len())
        .map(|i| {
            (0..p.len())
                .filter(|&j| crate::predicates::lex_cmp(p[j], p[i]) == std::cmp::Ordering::Greater)
                .count()
        })
        .collect()
}

fn rational_det(m: Vec<Vec<BigRational>>) -> BigRational {
    // Gaussian elimination over the rationals.
    let n = m.len();
    let mut m = m;
    let mut det = BigRational::one();
    for col in 0..n {
        let Some(pivot) = (col..n).find(|&r| !m[r][col].is_zero()) else {
            return BigRational::zero();
        };
        if pivot != col {
            m.swap(pivot, col);
            det = -det;
        }
        let p = m[col][col].clone();
        det *= &p;
        let (top, bottom) = m.split_at_mut(col + 1);
        let pivot_row = &top[col];
        for row in bottom.iter_mut() {
            let f = &row[col] / &p;
            if f.is_zero() {
                continue;
            }
            for (x, y) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= &f * y;
            }
        }
    }
    det
}

/// Sign of the in-circle determinant with an explicit lift `|p|² + δ^(k+1)` (`k` the
/// descending-lexicographic rank, `δ = 2^-200`), in exact rationals. A concrete stand-in for the
/// infinitesimal perturbation of [`crate::predicates::incircle_sos`], for tests.
pub fn exact_incircle_lifted(p: &[&[f64; 2]; 4]) -> i8 {
    let rank = rank_descending(p);
    let delta = BigRational::new(BigInt::one(), BigInt::one() << 200usize);
    let rows: Vec<Vec<BigRational>> = (0..4)
        .map(|i| {
            let x = rational(p[i][0]);
            let y = rational(p[i][1]);
            let mut w = &x * &x + &y * &y;
            let mut eps = delta.clone();
            for _ in 0..rank[i] {
                eps *= &delta;
            }
            w += eps;
            vec![x, y, w, BigRational::one()]
        })
        .collect();
    let d = rational_det(rows);
    if d.is_positive() {
        1
    } else if d.is_negative() {
        -1
    } else {
        0
    }
}

/// Sign of the in-sphere determinant with an explicit lift, as [`exact_incircle_lifted`], in
/// finer's orientation convention (positive inside a positive tetrahedron).
pub fn exact_insphere_lifted(p: &[&[f64; 3]; 5]) -> i8 {
    let rank = rank_descending(p);
    let delta = BigRational::new(BigInt::one(), BigInt::one() << 200usize);
    let rows: Vec<Vec<BigRational>> = (0..5)
        .map(|i| {
            let x = rational(p[i][0]);
            let y = rational(p[i][1]);
            let z = rational(p[i][2]);
            let mut w = &x * &x + &y * &y + &z * &z;
            let mut eps = delta.clone();
            for _ in 0..rank[i] {
                eps *= &delta;
            }
            w += eps;
            vec![x, y, z, w, BigRational::one()]
        })
        .collect();
    let d = rational_det(rows);
    // The 5×5 [x, y, z, w, 1] determinant is Shewchuk's insphere; ours is its negation.
    if d.is_positive() {
        -1
    } else if d.is_negative() {
        1
    } else {
        0
    }
}

/// Twice the exact signed area of a triangle, as a rational.
pub fn exact_area2(a: &[f64; 2], b: &[f64; 2], c: &[f64; 2]) -> BigRational {
    let (ax, ay) = (rational(a[0]), rational(a[1]));
    let (bx, by) = (rational(b[0]), rational(b[1]));
    let (cx, cy) = (rational(c[0]), rational(c[1]));
    (&bx - &ax) * (&cy - &ay) - (&by - &ay) * (&cx - &ax)
}

/// Six times the exact signed volume of a tetrahedron, as a rational.
pub fn exact_volume6(a: &[f64; 3], b: &[f64; 3], c: &[f64; 3], d: &[f64; 3]) -> BigRational {
    let r = |p: &[f64; 3]| [rational(p[0]), rational(p[1]), rational(p[2])];
    let (a, b, c, d) = (r(a), r(b), r(c), r(d));
    let rows: Vec<Vec<BigRational>> = [b, c, d]
        .iter()
        .map(|p| (0..3).map(|k| &p[k] - &a[k]).collect())
        .collect();
    rational_det(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decompose_round_trips() {
        for x in [1.0, -3.5, 1e-300, 5e-324, 1.7976931348623157e308, 0.1] {
            let (m, e) = decompose(x);
            assert_eq!(m as f64 * 2f64.powi(e), x, "{x}");
        }
    }

    #[test]
    fn concurrency_of_lines() {
        // y = x, y = 2 - x and x = 1 meet at (1, 1); y = 0.1 x + 0.3 misses it.
        let l1 = [[0.0, 0.0], [3.0, 3.0]];
        let l2 = [[0.0, 2.0], [2.0, 0.0]];
        let l3 = [[1.0, -5.0], [1.0, 7.0]];
        let l4 = [[0.0, 0.3], [10.0, 1.3]];
        assert!(exact_lines_concurrent(&[
            l1[0], l1[1], l2[0], l2[1], l3[0], l3[1]
        ]));
        assert!(!exact_lines_concurrent(&[
            l1[0], l1[1], l2[0], l2[1], l4[0], l4[1]
        ]));
        // Concurrent at a point that is not representable: (3.4, 3.4).
        let a = [
            [3.0, 4.0],
            [5.0, 1.0],
            [4.0, 1.0],
            [3.0, 5.0],
            [5.0, 5.0],
            [0.0, 0.0],
        ];
        assert!(exact_lines_concurrent(&a));
    }

    #[test]
    fn exact_signs_of_simple_cases() {
        assert_eq!(exact_orient2d(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0]), 1);
        assert_eq!(exact_orient2d(&[0.0, 0.0], &[1.0, 1.0], &[2.0, 2.0]), 0);
        assert_eq!(
            exact_incircle(&[0.0, 0.0], &[1.0, 0.0], &[0.0, 1.0], &[0.4, 0.4]),
            1
        );
        let o = [0.0, 0.0, 0.0];
        let x = [1.0, 0.0, 0.0];
        let y = [0.0, 1.0, 0.0];
        let z = [0.0, 0.0, 1.0];
        assert_eq!(exact_orient3d(&o, &x, &y, &z), 1);
        assert_eq!(exact_insphere(&o, &x, &y, &z, &[0.1, 0.1, 0.1]), 1);
        assert_eq!(exact_insphere(&o, &x, &y, &z, &[1.0, 1.0, 1.0]), 0);
        assert_eq!(exact_insphere(&o, &x, &y, &z, &[1.0, 1.0, 1.1]), -1);
    }
}
