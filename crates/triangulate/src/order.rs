//! Spatially coherent insertion order: a biased randomized insertion order (BRIO) whose rounds are
//! sorted along a Hilbert curve.
//!
//! Incremental Delaunay insertion costs the walk from the previous point to the new one plus the
//! size of the new point's conflict region. A Hilbert order makes walks short; randomization keeps
//! conflict regions small in expectation (Amenta, Choi and Rote, "Incremental constructions con
//! BRIO", 2003). We use the multiscale variant of CGAL's `spatial_sort`: shuffle deterministically,
//! then Hilbert-sort the last three quarters and recurse on the first quarter.
//!
//! The order depends only on the points and a fixed seed, so builds are reproducible.

use rayon::prelude::*;

/// Fraction of a round that is recursed on (the rest is sorted along the curve).
const RATIO: f64 = 0.25;
/// Below this many points a round is sorted in one piece.
const THRESHOLD: usize = 64;
/// Inputs smaller than this are sorted on one thread.
const PARALLEL_THRESHOLD: usize = 1 << 15;

/// SplitMix64: a tiny, well-mixed deterministic generator for the shuffle.
#[derive(Debug, Clone)]
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (n > 0), by Lemire's multiply-shift.
    pub(crate) fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

/// Bits per axis of the 2D curve: 65 536² cells is ample for any point count we index.
const BITS_2D: u32 = 16;

/// Hilbert curve digits for four levels at once: entry `state << 8 | x4 << 4 | y4` (the next
/// four bits of each coordinate, most significant first) holds the four base-4 digits in its
/// low byte and the orientation after them in bits 8–9. The orientation is which of the
/// curve's two reflections (swap the axes, complement both) apply to the remaining bits; they
/// commute, so two bits describe it. Built from the bit-at-a-time recurrence of [`hilbert_2d_bits`].
const HILBERT_TABLE: [u16; 1024] = {
    let mut table = [0u16; 1024];
    let mut i = 0;
    while i < 1024 {
        let (mut swap, mut flip) = (i >> 9 & 1 == 1, i >> 8 & 1 == 1);
        let (x4, y4) = ((i >> 4) & 15, i & 15);
        let mut digits = 0u16;
        let mut level = 4;
        while level > 0 {
            level -= 1;
            let (bx, by) = ((x4 >> level) & 1, (y4 >> level) & 1);
            let (mut tx, mut ty) = if swap { (by, bx) } else { (bx, by) };
            if flip {
                tx ^= 1;
                ty ^= 1;
            }
            digits = (digits << 2) | (((3 * tx) ^ ty) as u16);
            if ty == 0 {
                if tx == 1 {
                    flip = !flip;
                }
                swap = !swap;
            }
        }
        table[i] = digits | ((swap as u16) << 9) | ((flip as u16) << 8);
        i += 1;
    }
    table
};

/// Position on the 2D Hilbert curve of order 16 of the cell `(x, y)` (each below 2^16), four
/// levels per table look-up.
#[inline]
fn hilbert_2d(x: u32, y: u32) -> u64 {
    let mut state = 0usize;
    let mut d: u64 = 0;
    let mut shift = BITS_2D;
    while shift > 0 {
        shift -= 4;
        let cell = (((x >> shift) & 15) << 4 | ((y >> shift) & 15)) as usize;
        let entry = HILBERT_TABLE[state << 8 | cell];
        d = (d << 8) | u64::from(entry & 0xff);
        state = usize::from(entry >> 8);
    }
    d
}

/// Position on the 2D Hilbert curve of order 16 of the cell `(x, y)`, one bit per step: the
/// reference recurrence (the `xy2d` of the classic formulation).
#[cfg_attr(not(test), allow(dead_code))]
fn hilbert_2d_bits(mut x: u32, mut y: u32) -> u64 {
    let mut d: u64 = 0;
    let mut s: u32 = 1 << (BITS_2D - 1);
    while s > 0 {
        let rx = u32::from(x & s != 0);
        let ry = u32::from(y & s != 0);
        d += u64::from(s) * u64::from(s) * u64::from((3 * rx) ^ ry);
        // Rotate the quadrant so the curve stays continuous.
        if ry == 0 {
            if rx == 1 {
                x = (1 << BITS_2D) - 1 - x;
                y = (1 << BITS_2D) - 1 - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        s >>= 1;
    }
    d
}

/// Levels of the 3D curve of [`hilbert_3d`]: 2^21 cells per axis, so that a key fills 63 bits.
pub const BITS_3D: u32 = 21;

/// A state of the 3D curve's digit automaton, packed: bits 0–5 the axis permutation (two bits
/// per transformed axis naming the raw axis it reads), bits 6–8 the axes complemented, bit 9 the
/// parity carried by the Gray decoding. See [`HILBERT_3D_TABLE`].
const HILBERT_3D_START: u16 = 0b10_01_00;

/// The 3D curve of [`hilbert_3d_bits`] as an automaton, one level per look-up: entry
/// `state << 3 | cell` (`cell` = the level's bit of x, y, z in bits 0, 1, 2) holds the level's
/// three key bits in bits 0–2 and the next state above them.
///
/// Skilling's transform at one level only permutes and complements the lower bits of the three
/// coordinates depending on the level's (already transformed) bits, and his Gray decoding
/// complements every lower bit when the transformed z-digit of a level is odd; so the state
/// after any number of levels is a signed axis permutation plus one parity bit. The test
/// `table_hilbert_3d_equals_the_transpose_method` checks the table against the original.
const HILBERT_3D_TABLE: [u16; 8192] = {
    let mut table = [0u16; 8192];
    let mut state = 0usize;
    while state < 1024 {
        let mut cell = 0usize;
        while cell < 8 {
            let mut perm = [state & 3, (state >> 2) & 3, (state >> 4) & 3];
            let mut flip = [(state >> 6) & 1, (state >> 7) & 1, (state >> 8) & 1];
            let parity = (state >> 9) & 1;
            let mut w = [0usize; 3];
            let mut i = 0;
            while i < 3 {
                // perm entries of unused codes may be 3: read them as axis 0, never reached.
                let axis = if perm[i] < 3 { perm[i] } else { 0 };
                w[i] = ((cell >> axis) & 1) ^ flip[i];
                i += 1;
            }
            // Skilling's step for this level, acting on the transform of the lower bits.
            let mut i = 0;
            while i < 3 {
                if w[i] == 1 {
                    flip[0] ^= 1;
                } else {
                    let (p, f) = (perm[0], flip[0]);
                    perm[0] = perm[i];
                    flip[0] = flip[i];
                    perm[i] = p;
                    flip[i] = f;
                }
                i += 1;
            }
            let g0 = w[0];
            let g1 = w[1] ^ g0;
            let g2 = w[2] ^ g1;
            let digit = ((g0 ^ parity) << 2) | ((g1 ^ parity) << 1) | (g2 ^ parity);
            let next = perm[0]
                | (perm[1] << 2)
                | (perm[2] << 4)
                | (flip[0] << 6)
                | (flip[1] << 7)
                | (flip[2] << 8)
                | ((parity ^ g2) << 9);
            table[(state << 3) | cell] = ((next << 3) | digit) as u16;
            cell += 1;
        }
        state += 1;
    }
    table
};

/// Position on the 3D Hilbert curve of order 21 of the cell `c` (each coordinate below 2^21;
/// higher bits are ignored): the curve of Skilling's transpose method ("Programming the Hilbert
/// curve", 2004), one table look-up per level. Consecutive positions are face-adjacent cells.
#[inline]
pub fn hilbert_3d(c: [u32; 3]) -> u64 {
    let mut state = HILBERT_3D_START as usize;
    let mut key = 0u64;
    let mut b = BITS_3D;
    while b > 0 {
        b -= 1;
        let cell = ((c[0] >> b) & 1) | (((c[1] >> b) & 1) << 1) | (((c[2] >> b) & 1) << 2);
        let entry = HILBERT_3D_TABLE[(state << 3) | cell as usize];
        key = (key << 3) | u64::from(entry & 7);
        state = usize::from(entry >> 3);
    }
    key
}

/// Position on the 3D Hilbert curve of order 21 of the cell `c` (Skilling's transpose method,
/// "Programming the Hilbert curve", 2004), without data-dependent branches (they would be
/// mispredicted about half the time).
#[cfg_attr(not(test), allow(dead_code))]
fn hilbert_3d_bits(mut c: [u32; 3]) -> u64 {
    const BITS: u32 = 21;
    let m: u32 = 1 << (BITS - 1);
    // Inverse undo of excess work.
    let mut q = m;
    while q > 1 {
        let p = q - 1;
        for i in 0..3 {
            // All ones when bit q of c[i] is set: then invert the low bits of c[0], else
            // exchange them between c[0] and c[i].
            let set = 0u32.wrapping_sub(u32::from(c[i] & q != 0));
            let t = (c[0] ^ c[i]) & p & !set;
            c[0] ^= (p & set) | t;
            c[i] ^= t;
        }
        q >>= 1;
    }
    // Gray encode.
    for i in 1..3 {
        c[i] ^= c[i - 1];
    }
    let mut t = 0;
    let mut q = m;
    while q > 1 {
        t ^= (q - 1) & 0u32.wrapping_sub(u32::from(c[2] & q != 0));
        q >>= 1;
    }
    for v in &mut c {
        *v ^= t;
    }
    // Interleave the transposed bits, most significant first: bit b of c[0], c[1], c[2] goes
    // to bits 3b + 2, 3b + 1, 3b.
    (spread_3(c[0]) << 2) | (spread_3(c[1]) << 1) | spread_3(c[2])
}

/// The low 21 bits of `x` moved to every third bit (bit `b` to bit `3b`).
#[cfg_attr(not(test), allow(dead_code))]
fn spread_3(x: u32) -> u64 {
    let mut x = u64::from(x) & 0x1f_ffff;
    x = (x | (x << 32)) & 0x001f_0000_0000_ffff;
    x = (x | (x << 16)) & 0x001f_0000_ff00_00ff;
    x = (x | (x << 8)) & 0x100f_00f0_0f00_f00f;
    x = (x | (x << 4)) & 0x10c3_0c30_c30c_30c3;
    x = (x | (x << 2)) & 0x1249_2492_4924_9249;
    x
}

fn quantizer(lo: f64, hi: f64, levels: f64) -> impl Fn(f64) -> u32 {
    let span = hi - lo;
    let scale = if span > 0.0 && span.is_finite() {
        (levels - 1.0) / span
    } else {
        0.0
    };
    move |x: f64| {
        let q = ((x - lo) * scale).floor();
        q.clamp(0.0, levels - 1.0) as u32
    }
}

/// Hilbert keys of `points` relative to their bounding box.
#[cfg(test)]
pub(crate) fn hilbert_keys_2d(points: &[[f64; 2]]) -> Vec<u64> {
    let (lo, hi) = bounding_box(points);
    let levels = f64::from(1u32 << BITS_2D);
    let qx = quantizer(lo[0], hi[0], levels);
    let qy = quantizer(lo[1], hi[1], levels);
    let key = |p: &[f64; 2]| hilbert_2d(qx(p[0]), qy(p[1]));
    if points.len() >= PARALLEL_THRESHOLD {
        points.par_iter().map(key).collect()
    } else {
        points.iter().map(key).collect()
    }
}

/// Hilbert keys of `points` relative to their bounding box.
pub(crate) fn hilbert_keys_3d(points: &[[f64; 3]]) -> Vec<u64> {
    let (lo, hi) = bounding_box(points);
    let levels = f64::from(1u32 << 21);
    let q: [_; 3] = std::array::from_fn(|k| quantizer(lo[k], hi[k], levels));
    let key = |p: &[f64; 3]| hilbert_3d([q[0](p[0]), q[1](p[1]), q[2](p[2])]);
    if points.len() >= PARALLEL_THRESHOLD {
        points.par_iter().map(key).collect()
    } else {
        points.iter().map(key).collect()
    }
}

/// Axis-aligned bounding box `(min, max)` of a non-empty point slice (zeros when empty).
pub fn bounding_box<const D: usize>(points: &[[f64; D]]) -> ([f64; D], [f64; D]) {
    let Some(first) = points.first() else {
        return ([0.0; D], [0.0; D]);
    };
    let mut lo = *first;
    let mut hi = *first;
    for p in points {
        for k in 0..D {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

/// Orders `0..keys.len()` as BRIO rounds, each sorted by key.
pub(crate) fn brio_order(keys: &[u64], seed: u64) -> Vec<u32> {
    let n = keys.len();
    let mut items: Vec<(u64, u32)> = (0..n as u32).map(|i| (keys[i as usize], i)).collect();
    let mut rng = SplitMix64::new(seed ^ (n as u64).wrapping_mul(0x2545_f491_4f6c_dd1d));
    for i in (1..n).rev() {
        let j = rng.below(i + 1);
        items.swap(i, j);
    }
    multiscale_sort(&mut items);
    items.into_iter().map(|(_, i)| i).collect()
}

/// The BRIO rounds of `n` items, first to last, as index ranges of the insertion order: each
/// round is sorted along the curve on its own; the first rounds are small.
pub(crate) fn brio_rounds(n: usize) -> Vec<std::ops::Range<usize>> {
    let mut rounds = Vec::new();
    let mut end = n;
    while end > 0 {
        let head = if end <= THRESHOLD {
            0
        } else {
            (end as f64 * RATIO) as usize
        };
        rounds.push(head..end);
        end = head;
    }
    rounds.reverse();
    rounds
}

fn multiscale_sort<T: Ord + Send>(items: &mut [T]) {
    for round in brio_rounds(items.len()) {
        let tail = &mut items[round];
        if tail.len() >= PARALLEL_THRESHOLD {
            tail.par_sort_unstable();
        } else {
            tail.sort_unstable();
        }
    }
}

/// The insertion order finer uses for a 2D point set: BRIO rounds along a Hilbert curve.
///
/// The same order as [`brio_order`] of the Hilbert keys, computed on packed `key << 32 | index`
/// words (a 2D key has 32 bits), which halves the memory traffic of the shuffle and the sorts.
pub fn insertion_order_2d(points: &[[f64; 2]]) -> Vec<u32> {
    let (lo, hi) = bounding_box(points);
    let levels = f64::from(1u32 << BITS_2D);
    let qx = quantizer(lo[0], hi[0], levels);
    let qy = quantizer(lo[1], hi[1], levels);
    let word = |(i, p): (usize, &[f64; 2])| (hilbert_2d(qx(p[0]), qy(p[1])) << 32) | i as u64;
    let mut items: Vec<u64> = if points.len() >= PARALLEL_THRESHOLD {
        points.par_iter().enumerate().map(word).collect()
    } else {
        points.iter().enumerate().map(word).collect()
    };
    let n = items.len();
    let mut rng = SplitMix64::new(0x005e_ed2d ^ (n as u64).wrapping_mul(0x2545_f491_4f6c_dd1d));
    for i in (1..n).rev() {
        let j = rng.below(i + 1);
        items.swap(i, j);
    }
    multiscale_sort(&mut items);
    items.into_iter().map(|w| w as u32).collect()
}

/// The insertion order finer uses for a 3D point set: BRIO rounds along a Hilbert curve.
pub fn insertion_order_3d(points: &[[f64; 3]]) -> Vec<u32> {
    insertion_order_3d_with_keys(points).0
}

/// [`insertion_order_3d`] and the points' Hilbert keys (in input order): within each round of
/// [`brio_rounds`], the order sorts the keys.
pub(crate) fn insertion_order_3d_with_keys(points: &[[f64; 3]]) -> (Vec<u32>, Vec<u64>) {
    let keys = hilbert_keys_3d(points);
    (brio_order(&keys, 0x005e_ed3d), keys)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hilbert_2d_is_a_bijection_with_unit_steps_on_a_small_grid() {
        // The top bits of a 32-bit-per-axis curve restricted to a 4×4 corner visit cells in curve
        // order; check adjacency of consecutive cells on an 8×8 grid of scaled coordinates.
        let n = 8u32;
        let shift = BITS_2D - 3;
        let mut cells: Vec<(u64, u32, u32)> = (0..n)
            .flat_map(|x| (0..n).map(move |y| (hilbert_2d(x << shift, y << shift), x, y)))
            .collect();
        cells.sort_unstable();
        for w in cells.windows(2) {
            let dx = w[0].1.abs_diff(w[1].1);
            let dy = w[0].2.abs_diff(w[1].2);
            assert_eq!(dx + dy, 1, "{w:?}");
        }
    }

    #[test]
    fn table_hilbert_equals_the_bitwise_recurrence() {
        let mut rng = SplitMix64::new(9);
        for _ in 0..100_000 {
            let (x, y) = (rng.below(1 << 16) as u32, rng.below(1 << 16) as u32);
            assert_eq!(hilbert_2d(x, y), hilbert_2d_bits(x, y), "{x} {y}");
        }
        for (x, y) in [
            (0, 0),
            (65535, 0),
            (0, 65535),
            (65535, 65535),
            (12345, 54321),
        ] {
            assert_eq!(hilbert_2d(x, y), hilbert_2d_bits(x, y));
        }
    }

    #[test]
    fn table_hilbert_3d_equals_the_transpose_method() {
        let mut rng = SplitMix64::new(11);
        for _ in 0..200_000 {
            let c = [0; 3].map(|_: u32| rng.below(1 << 21) as u32);
            assert_eq!(hilbert_3d(c), hilbert_3d_bits(c), "{c:?}");
        }
        let top = (1 << 21) - 1;
        for c in [
            [0, 0, 0],
            [top, 0, 0],
            [0, top, 0],
            [0, 0, top],
            [top, top, top],
        ] {
            assert_eq!(hilbert_3d(c), hilbert_3d_bits(c), "{c:?}");
        }
    }

    #[test]
    fn hilbert_3d_has_unit_steps_on_a_small_grid() {
        let n = 4u32;
        let shift = 21 - 2;
        let mut cells = Vec::new();
        for x in 0..n {
            for y in 0..n {
                for z in 0..n {
                    cells.push((hilbert_3d([x << shift, y << shift, z << shift]), [x, y, z]));
                }
            }
        }
        cells.sort_unstable();
        for w in cells.windows(2) {
            let d: u32 = (0..3).map(|k| w[0].1[k].abs_diff(w[1].1[k])).sum();
            assert_eq!(d, 1, "{w:?}");
        }
        let mut keys: Vec<u64> = cells.iter().map(|c| c.0).collect();
        keys.dedup();
        assert_eq!(keys.len(), 64);
    }

    #[test]
    fn packed_2d_order_equals_the_generic_brio_order() {
        let mut rng = SplitMix64::new(5);
        for n in [0usize, 1, 7, 100, 70_000] {
            let pts: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.next_u64() as f64, (rng.next_u64() % 64) as f64])
                .collect();
            let generic = brio_order(&hilbert_keys_2d(&pts), 0x005e_ed2d);
            assert_eq!(insertion_order_2d(&pts), generic);
        }
    }

    #[test]
    fn order_is_a_deterministic_permutation() {
        let mut rng = SplitMix64::new(1);
        let pts: Vec<[f64; 2]> = (0..5000)
            .map(|_| [rng.next_u64() as f64, rng.next_u64() as f64])
            .collect();
        let a = insertion_order_2d(&pts);
        let b = insertion_order_2d(&pts);
        assert_eq!(a, b);
        let mut sorted = a.clone();
        sorted.sort_unstable();
        assert!(sorted.iter().enumerate().all(|(i, &v)| i as u32 == v));
    }

    #[test]
    fn rounds_tile_the_order_and_each_is_sorted_along_the_curve() {
        for n in [0, 1, 63, 64, 65, 1000, 40_000] {
            let rounds = brio_rounds(n);
            let mut next = 0;
            for r in &rounds {
                assert_eq!(r.start, next);
                assert!(r.end > r.start);
                next = r.end;
            }
            assert_eq!(next, n);
        }
        let mut rng = SplitMix64::new(2);
        let pts: Vec<[f64; 3]> = (0..40_000)
            .map(|_| [0, 1, 2].map(|_| rng.next_u64() as f64))
            .collect();
        let (order, keys) = insertion_order_3d_with_keys(&pts);
        assert_eq!(order, insertion_order_3d(&pts));
        for r in brio_rounds(pts.len()) {
            let round: Vec<u64> = order[r].iter().map(|&i| keys[i as usize]).collect();
            assert!(round.windows(2).all(|w| w[0] <= w[1]));
        }
    }
}
