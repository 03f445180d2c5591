//! Basic 3D Delaunay cases: small fixed inputs, grids, random points, errors.

use finer_triangulate::{Error, delaunay_3d};

fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn smoke() {
    let cube: Vec<[f64; 3]> = (0..8)
        .map(|i| [(i & 1) as f64, (i >> 1 & 1) as f64, (i >> 2) as f64])
        .collect();
    let t = delaunay_3d(&cube).unwrap();
    t.validate().unwrap();
    let mut s = 3u64;
    let pts: Vec<[f64; 3]> = (0..5000)
        .map(|_| [lcg(&mut s), lcg(&mut s), lcg(&mut s)])
        .collect();
    let t = delaunay_3d(&pts).unwrap();
    t.validate().unwrap();
    let n = 8;
    let grid: Vec<[f64; 3]> = (0..n * n * n)
        .map(|i| [(i % n) as f64, (i / n % n) as f64, (i / n / n) as f64])
        .collect();
    let t = delaunay_3d(&grid).unwrap();
    t.validate().unwrap();
    assert!(matches!(
        delaunay_3d(&[[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
        Err(Error::TooFewPoints { .. })
    ));
}
