//! Decoding fuzzer bytes into point sets and segments, and the checks both targets share.
//!
//! The decoder favours the inputs that break triangulators: small integer coordinates (many
//! duplicates, collinear runs, cocircular quadruples), repeated coordinates, special values (NaN,
//! ±∞, ±0, the limits of the supported range and just beyond them), and raw `f64` bit patterns.

use finer_triangulate::Error;
use finer_triangulate::exact::exact_orient2d;
use finer_triangulate::predicates::check_coordinate;

/// Most points a fuzz input decodes to (keeps each run fast).
pub const MAX_POINTS: usize = 1500;
/// Most segments a fuzz input decodes to.
pub const MAX_SEGMENTS: usize = 48;

/// Reads bytes from the front of the input, yielding zeros once it runs out.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    /// Whether all bytes have been read.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The next byte, or 0.
    pub fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }

    /// The next little-endian `u64` (zero-padded).
    pub fn u64(&mut self) -> u64 {
        let mut x = 0u64;
        for k in 0..8 {
            x |= u64::from(self.u8()) << (8 * k);
        }
        x
    }
}

const SPECIAL: [f64; 14] = [
    0.0,
    -0.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    1.0,
    -1.0,
    finer_triangulate::predicates::MAX_COORDINATE,
    finer_triangulate::predicates::MIN_COORDINATE,
    1.5 * finer_triangulate::predicates::MAX_COORDINATE,
    0.5 * finer_triangulate::predicates::MIN_COORDINATE,
];

/// Decodes a point set. The first byte picks a scale for the integer coordinates (1, tiny, huge,
/// or a fraction that makes near-degenerate rounded points); then each coordinate is one tag byte
/// and its payload.
pub fn points(b: &mut Bytes<'_>) -> Vec<[f64; 2]> {
    let scale = match b.u8() % 6 {
        0 | 1 => 1.0,
        2 => 2f64.powi(-120),
        3 => 2f64.powi(120),
        4 => 0.1,
        _ => 1.0 / 3.0,
    };
    let count = usize::from(b.u8()) * 8 + usize::from(b.u8() % 8);
    let mut out: Vec<[f64; 2]> = Vec::new();
    let coord = |b: &mut Bytes<'_>, out: &[[f64; 2]], axis: usize| -> f64 {
        let tag = b.u8();
        match tag % 16 {
            // Small integers: the degenerate workhorse.
            0..=8 => f64::from(tag / 16) * scale,
            9 => f64::from(b.u8()) * scale - 128.0 * scale,
            10 => SPECIAL[usize::from(b.u8()) % SPECIAL.len()],
            11 => f64::from_bits(b.u64()),
            // Repeat a coordinate of an earlier point (duplicates, shared lines).
            12 | 13 if !out.is_empty() => out[usize::from(b.u8()) % out.len()][axis],
            // A nudge of an earlier coordinate by a few ulps (near-degenerate).
            14 if !out.is_empty() => {
                let mut x = out[usize::from(b.u8()) % out.len()][axis];
                for _ in 0..(b.u8() % 4) {
                    x = x.next_up();
                }
                x
            }
            _ => (f64::from(b.u8()) + f64::from(b.u8()) / 256.0) * scale,
        }
    };
    while out.len() < count.min(MAX_POINTS) && !b.is_empty() {
        let x = coord(b, &out, 0);
        let y = coord(b, &out, 1);
        out.push([x, y]);
    }
    out
}

/// Decodes up to [`MAX_SEGMENTS`] segments on `n` points (indices may be out of range on purpose).
pub fn segments(b: &mut Bytes<'_>, n: usize) -> Vec<[u32; 2]> {
    let count = usize::from(b.u8()) % (MAX_SEGMENTS + 1);
    let m = (n + 2).max(1) as u32;
    (0..count)
        .map(|_| {
            let a = u32::from(b.u8()) | (u32::from(b.u8()) << 8);
            let c = u32::from(b.u8()) | (u32::from(b.u8()) << 8);
            [a % m, c % m]
        })
        .collect()
}

/// Number of distinct points (with `-0 == 0`).
pub fn distinct(points: &[[f64; 2]]) -> usize {
    let mut keys: Vec<[u64; 2]> = points
        .iter()
        .map(|p| [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()])
        .collect();
    keys.sort_unstable();
    keys.dedup();
    keys.len()
}

/// Whether all points lie on one line (exactly).
pub fn collinear(points: &[[f64; 2]]) -> bool {
    let Some(a) = points.first() else { return true };
    let Some(b) = points.iter().find(|p| *p != a) else {
        return true;
    };
    points.iter().all(|c| exact_orient2d(a, b, c) == 0)
}

/// Index and axis of the first coordinate the triangulation must refuse, if any.
pub fn first_bad_coordinate(points: &[[f64; 2]]) -> Option<(usize, usize)> {
    points.iter().enumerate().find_map(|(i, p)| {
        (0..2)
            .find(|&k| check_coordinate(p[k]).is_err())
            .map(|k| (i, k))
    })
}

/// Panics unless `err` is the right typed error for `points`.
pub fn check_point_error(points: &[[f64; 2]], err: &Error) {
    let bad = first_bad_coordinate(points);
    match *err {
        Error::NonFinite { index, axis, value } => {
            assert_eq!(bad, Some((index, axis)), "{err}");
            assert!(!value.is_finite() && !points[index][axis].is_finite());
        }
        Error::OutOfRange { index, axis, value } => {
            assert_eq!(bad, Some((index, axis)), "{err}");
            assert!(value.is_finite());
        }
        Error::TooFewPoints { distinct: d, .. } => {
            assert_eq!(bad, None, "{err}");
            assert!(d < 3);
            assert_eq!(d, distinct(points), "{err}");
        }
        Error::Degenerate { distinct: d, .. } => {
            assert_eq!(bad, None, "{err}");
            assert_eq!(d, distinct(points), "{err}");
            assert!(collinear(points), "{err}");
        }
        ref other => panic!("unexpected error for a point set: {other}"),
    }
}
