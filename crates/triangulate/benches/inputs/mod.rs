//! Deterministic benchmark inputs shared by the 2D benchmark binaries.
#![allow(dead_code)]

/// SplitMix64, so every run and every binary sees the same points.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `n` uniform random points in the unit square.
pub fn uniform(n: usize, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = Rng(seed);
    (0..n).map(|_| [rng.unit(), rng.unit()]).collect()
}

/// The `side × side` integer grid.
pub fn grid(side: usize) -> Vec<[f64; 2]> {
    (0..side)
        .flat_map(|i| (0..side).map(move |j| [i as f64, j as f64]))
        .collect()
}

/// `side²` random convex polygons, one inside each unit cell of a `side × side` grid (so they do
/// not overlap), each with `corners` vertices at sorted random angles on a circle of random radius.
/// Returns the vertices and the polygons' edges as index pairs.
pub fn polygons(side: usize, corners: usize, seed: u64) -> (Vec<[f64; 2]>, Vec<[u32; 2]>) {
    let mut rng = Rng(seed);
    let mut points = Vec::with_capacity(side * side * corners);
    let mut edges = Vec::with_capacity(side * side * corners);
    for i in 0..side {
        for j in 0..side {
            let (cx, cy) = (i as f64 + 0.5, j as f64 + 0.5);
            let r = 0.2 + 0.25 * rng.unit();
            let mut angles: Vec<f64> = (0..corners)
                .map(|_| rng.unit() * std::f64::consts::TAU)
                .collect();
            angles.sort_by(f64::total_cmp);
            let first = points.len() as u32;
            for a in angles {
                points.push([cx + r * a.cos(), cy + r * a.sin()]);
            }
            for k in 0..corners as u32 {
                edges.push([first + k, first + (k + 1) % corners as u32]);
            }
        }
    }
    (points, edges)
}
