//! Degenerate and large 3D inputs: integer grids, points on a sphere (near and exactly
//! cospherical), many duplicates, flat inputs, bad coordinates. The largest sizes run with
//! `FINER_STRESS=1`; smaller versions run by default.

mod dt3_support;

use dt3_support::{Rng, distinct, grid, tetra_set, uniform};
use finer_triangulate::{DelaunayMesh3, Error, delaunay_3d};

fn stress() -> bool {
    std::env::var("FINER_STRESS").is_ok_and(|v| v == "1")
}

#[test]
fn integer_grid() {
    let n = if stress() { 50 } else { 16 };
    let pts = grid(n);
    let t = delaunay_3d(&pts).unwrap();
    t.validate().unwrap();
    assert_eq!(t.duplicates().count(), 0);
    // Every unit cube is cut into at least 5 tetrahedra; the hull is two triangles per square.
    let cubes = (n - 1).pow(3);
    assert!(t.tetrahedra().len() >= 5 * cubes);
    assert_eq!(t.hull().len(), 12 * (n - 1) * (n - 1));
    // The same point set in reverse order gives the same tetrahedra.
    let mut rev = pts.clone();
    rev.reverse();
    assert_eq!(tetra_set(&t), tetra_set(&delaunay_3d(&rev).unwrap()));
}

#[test]
fn points_near_a_sphere() {
    let n = if stress() { 100_000 } else { 20_000 };
    let mut r = Rng(5);
    let pts: Vec<[f64; 3]> = (0..n)
        .map(|_| {
            loop {
                let v = [
                    2.0 * r.unit() - 1.0,
                    2.0 * r.unit() - 1.0,
                    2.0 * r.unit() - 1.0,
                ];
                let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                if l > 0.1 && l <= 1.0 {
                    break [v[0] / l, v[1] / l, v[2] / l];
                }
            }
        })
        .collect();
    let t = delaunay_3d(&pts).unwrap();
    t.validate().unwrap();
}

#[test]
fn points_exactly_on_a_sphere() {
    // All integer points with x² + y² + z² = N: exactly cospherical, so every in-sphere test
    // between them is a tie decided by the perturbation.
    let big: i64 = if stress() { 203_401 } else { 7_225 };
    let r = (big as f64).sqrt() as i64 + 1;
    let mut pts = Vec::new();
    for x in -r..=r {
        for y in -r..=r {
            let z2 = big - x * x - y * y;
            if z2 < 0 {
                continue;
            }
            let z = (z2 as f64).sqrt() as i64;
            for z in [z - 1, z, z + 1] {
                if z >= 0 && z * z == z2 {
                    pts.push([x as f64, y as f64, z as f64]);
                    if z > 0 {
                        pts.push([x as f64, y as f64, -z as f64]);
                    }
                }
            }
        }
    }
    assert!(pts.len() > 300, "{}", pts.len());
    let t = delaunay_3d(&pts).unwrap();
    t.validate().unwrap();
    // All points are on the hull.
    let mut on_hull = vec![false; pts.len()];
    for f in t.hull() {
        for &v in f {
            on_hull[v as usize] = true;
        }
    }
    assert!(on_hull.iter().all(|&h| h));
}

#[test]
fn many_duplicates() {
    let (n, k) = if stress() {
        (1_000_000, 100_000)
    } else {
        (60_000, 3_000)
    };
    let base = uniform(k, 9);
    let mut r = Rng(10);
    let pts: Vec<[f64; 3]> = (0..n).map(|_| base[r.below(k as u64) as usize]).collect();
    let t = delaunay_3d(&pts).unwrap();
    t.validate().unwrap();
    assert_eq!(t.duplicates().count(), n - distinct(&pts));
    for (i, r) in t.duplicates() {
        assert_eq!(pts[i as usize], pts[r as usize]);
        assert_eq!(t.representative(r), r);
    }
}

#[test]
fn uniform_points() {
    let n = if stress() { 1_000_000 } else { 50_000 };
    let t = delaunay_3d(&uniform(n, 1)).unwrap();
    if n <= 100_000 {
        t.validate().unwrap();
    }
    // Random points: about 6.7 tetrahedra per point.
    let ratio = t.tetrahedra().len() as f64 / n as f64;
    assert!((6.0..7.5).contains(&ratio), "{ratio}");
}

#[test]
fn two_skew_lines_give_quadratically_many_tetrahedra() {
    let m = 40;
    let mut pts = Vec::new();
    for i in 0..m {
        pts.push([i as f64, 0.0, 0.0]);
        pts.push([0.0, i as f64 + 0.5, 1.0]);
    }
    let t = delaunay_3d(&pts).unwrap();
    t.validate().unwrap();
    assert_eq!(t.tetrahedra().len(), (m - 1) * (m - 1));
}

#[test]
fn flat_inputs_are_rejected_clearly() {
    let plane: Vec<[f64; 3]> = (0..100)
        .map(|i| [(i % 10) as f64, (i / 10) as f64, 0.0])
        .collect();
    let e = delaunay_3d(&plane).unwrap_err();
    assert_eq!(
        e,
        Error::Degenerate {
            distinct: 100,
            dim: 3,
            what: "plane"
        }
    );
    assert!(e.to_string().contains("plane"), "{e}");
    // A tilted plane x + y + z = 6 through integer points.
    let tilted: Vec<[f64; 3]> = (0..7)
        .flat_map(|x| (0..7 - x).map(move |y| [x as f64, y as f64, (6 - x - y) as f64]))
        .collect();
    assert!(matches!(
        delaunay_3d(&tilted),
        Err(Error::Degenerate { what: "plane", .. })
    ));
    let line: Vec<[f64; 3]> = (0..50)
        .map(|i| [i as f64, 2.0 * i as f64, -(i as f64)])
        .collect();
    let e = delaunay_3d(&line).unwrap_err();
    assert!(
        matches!(
            e,
            Error::Degenerate {
                what: "line",
                distinct: 50,
                ..
            }
        ),
        "{e}"
    );
    let few = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
    ];
    assert_eq!(
        delaunay_3d(&few).unwrap_err(),
        Error::TooFewPoints {
            distinct: 3,
            dim: 3,
            needed: 4
        }
    );
    assert!(matches!(
        delaunay_3d(&[]),
        Err(Error::TooFewPoints { distinct: 0, .. })
    ));
    assert!(matches!(
        delaunay_3d(&[[1.0, 2.0, 3.0]; 10]),
        Err(Error::TooFewPoints { distinct: 1, .. })
    ));
    // A plane plus one point just off it is fine.
    let mut almost = plane.clone();
    almost.push([4.5, 4.5, 1e-300_f64.max(1e-40)]);
    delaunay_3d(&almost).unwrap().validate().unwrap();
}

#[test]
fn bad_coordinates_are_rejected() {
    let mut pts = uniform(20, 3);
    pts[7][2] = f64::NAN;
    assert!(matches!(
        delaunay_3d(&pts),
        Err(Error::NonFinite {
            index: 7,
            axis: 2,
            ..
        })
    ));
    pts[7][2] = 0.5;
    pts[3][0] = f64::NEG_INFINITY;
    assert!(matches!(
        delaunay_3d(&pts),
        Err(Error::NonFinite {
            index: 3,
            axis: 0,
            ..
        })
    ));
    pts[3][0] = 1e300;
    assert!(matches!(
        delaunay_3d(&pts),
        Err(Error::OutOfRange {
            index: 3,
            axis: 0,
            ..
        })
    ));
    pts[3][0] = 0.25;
    let mut m = DelaunayMesh3::new(&pts).unwrap();
    assert!(matches!(
        m.insert([0.1, f64::NAN, 0.2]),
        Err(Error::NonFinite {
            index: 20,
            axis: 1,
            ..
        })
    ));
    assert!(matches!(
        m.insert([0.1, 0.2, -1e-300]),
        Err(Error::OutOfRange {
            index: 20,
            axis: 2,
            ..
        })
    ));
    m.validate().unwrap();
    assert_eq!(m.points().len(), 20);
}

#[test]
fn tiny_and_huge_coordinates() {
    for scale in [1e-38, 1e38, 3.0] {
        let pts: Vec<[f64; 3]> = uniform(2000, 4)
            .into_iter()
            .map(|p| p.map(|x| x * scale))
            .collect();
        delaunay_3d(&pts).unwrap().validate().unwrap();
        let g: Vec<[f64; 3]> = grid(6).into_iter().map(|p| p.map(|x| x * scale)).collect();
        delaunay_3d(&g).unwrap().validate().unwrap();
    }
}

/// Removing many vertices, interior and on the hull, from uniform points and from a grid (every
/// removal a cospherical tie): the result is the tetrahedralization of the points left.
#[test]
fn many_removals() {
    let (n, g) = if stress() { (50_000, 20) } else { (4_000, 8) };
    for pts in [uniform(n, 21), grid(g)] {
        let mut m = DelaunayMesh3::new(&pts).unwrap();
        let mut r = Rng(22);
        let mut alive = vec![true; pts.len()];
        for _ in 0..pts.len() / 3 {
            let v = r.below(pts.len() as u64) as u32;
            if alive[v as usize] {
                m.remove(v).unwrap();
                alive[v as usize] = false;
            }
        }
        let t = m.to_triangulation();
        t.validate().unwrap();
        let left: Vec<[f64; 3]> = pts
            .iter()
            .zip(&alive)
            .filter(|&(_, &a)| a)
            .map(|(p, _)| *p)
            .collect();
        assert_eq!(tetra_set(&t), tetra_set(&delaunay_3d(&left).unwrap()));
        assert_eq!(t.duplicates().count(), 0);
    }
}
