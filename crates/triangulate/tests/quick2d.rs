use finer_triangulate::delaunay_2d;

#[test]
fn square_and_grid() {
    let t = delaunay_2d(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]).unwrap();
    t.validate().unwrap();
    assert_eq!(t.triangles().len(), 2);
    let grid: Vec<[f64; 2]> = (0..30)
        .flat_map(|i| (0..30).map(move |j| [i as f64, j as f64]))
        .collect();
    let t = delaunay_2d(&grid).unwrap();
    t.validate().unwrap();
    assert_eq!(t.triangles().len(), 2 * 29 * 29);
    let mut s = 1u64;
    let pts: Vec<[f64; 2]> = (0..20000)
        .map(|_| {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
            let a = (s >> 11) as f64 / (1u64 << 53) as f64;
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
            let b = (s >> 11) as f64 / (1u64 << 53) as f64;
            [a, b]
        })
        .collect();
    let t = delaunay_2d(&pts).unwrap();
    t.validate().unwrap();
}
