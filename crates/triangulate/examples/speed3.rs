fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let mut s = 1u64;
    let mut r = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let pts: Vec<[f64; 3]> = (0..n).map(|_| [r(), r(), r()]).collect();
    let t0 = std::time::Instant::now();
    let order = finer_triangulate::order::insertion_order_3d(&pts);
    let t1 = t0.elapsed();
    let t = finer_triangulate::delaunay_3d(&pts).unwrap();
    println!(
        "order {:?} total {:?} tets {}",
        t1,
        t0.elapsed() - t1,
        t.tetrahedra().len()
    );
    drop(order);
}
