//! The point sets of the 3D benchmarks, generated identically by `cgal_delaunay_3d.py`
//! (SplitMix64 with a fixed seed; coordinate `k` of point `i` is draw `3 i + k`, `(z >> 11) / 2^53`).

/// Seed of the uniform point sets.
pub const SEED: u64 = 0x5eed;

/// `n` points uniform in the unit cube.
pub fn uniform(n: usize) -> Vec<[f64; 3]> {
    let mut state = SEED;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n).map(|_| [next(), next(), next()]).collect()
}

/// The `n × n × n` integer grid, x fastest.
pub fn grid(n: usize) -> Vec<[f64; 3]> {
    (0..n * n * n)
        .map(|i| [(i % n) as f64, (i / n % n) as f64, (i / n / n) as f64])
        .collect()
}

/// A checksum both generators print, to show they made the same points.
pub fn checksum(points: &[[f64; 3]]) -> f64 {
    points.iter().flatten().sum()
}

/// The named case: `uniform N` or `grid N`.
pub fn case(kind: &str, n: usize) -> Option<Vec<[f64; 3]>> {
    match kind {
        "uniform" => Some(uniform(n)),
        "grid" => Some(grid(n)),
        _ => None,
    }
}
