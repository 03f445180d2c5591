//! Property tests of 2D Delaunay triangulation on random and degenerate inputs.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use common::{Rng, assert_globally_delaunay_exact, geometric_triangles};
use finer_triangulate::exact::exact_orient2d;
use finer_triangulate::{Error, Location2, NO_NEIGHBOR, Triangulation2, delaunay_2d};
use proptest::prelude::*;

fn distinct_count(points: &[[f64; 2]]) -> usize {
    let mut keys: Vec<[u64; 2]> = points
        .iter()
        .map(|p| [(p[0] + 0.0).to_bits(), (p[1] + 0.0).to_bits()])
        .collect();
    keys.sort_unstable();
    keys.dedup();
    keys.len()
}

fn all_collinear(points: &[[f64; 2]]) -> bool {
    let Some(a) = points.first() else { return true };
    let Some(b) = points.iter().find(|p| *p != a) else {
        return true;
    };
    points.iter().all(|c| exact_orient2d(a, b, c) == 0)
}

/// Builds, and checks the outcome is right whether it is a triangulation or an error.
fn check(points: &[[f64; 2]]) -> Option<Triangulation2> {
    match delaunay_2d(points) {
        Ok(t) => {
            t.validate().unwrap();
            assert!(!all_collinear(points));
            Some(t)
        }
        Err(Error::TooFewPoints { distinct, .. }) => {
            assert_eq!(distinct, distinct_count(points));
            assert!(distinct < 3);
            None
        }
        Err(Error::Degenerate { .. }) => {
            assert!(all_collinear(points));
            None
        }
        Err(e) => panic!("unexpected error {e}"),
    }
}

fn general_points() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec((0.0..1.0f64, 0.0..1.0f64).prop_map(|(x, y)| [x, y]), 3..150)
}

/// Small integer coordinates: many duplicates, collinear and cocircular quadruples.
fn degenerate_points() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec(
        (0i32..7, 0i32..7).prop_map(|(x, y)| [f64::from(x), f64::from(y)]),
        1..120,
    )
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(96)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn random_points_are_valid_and_globally_delaunay(points in general_points()) {
        if let Some(t) = check(&points) {
            assert_globally_delaunay_exact(&t);
            // Euler for a triangulated disc with h hull vertices: T = 2V - h - 2.
            let v = distinct_count(&points);
            prop_assert_eq!(t.triangles().len(), 2 * v - t.hull().len() - 2);
        }
    }

    #[test]
    fn degenerate_points_are_valid_and_globally_delaunay(points in degenerate_points()) {
        if let Some(t) = check(&points) {
            assert_globally_delaunay_exact(&t);
            for (i, r) in t.duplicates() {
                prop_assert_eq!(points[i as usize], points[r as usize]);
                prop_assert!(r < i, "the first occurrence stands for its duplicates");
            }
        }
    }

    #[test]
    fn result_does_not_depend_on_input_order(points in degenerate_points(), seed in any::<u64>()) {
        let mut shuffled = points.clone();
        let mut rng = Rng(seed | 1);
        for i in (1..shuffled.len()).rev() {
            let j = rng.below(i as u64 + 1) as usize;
            shuffled.swap(i, j);
        }
        match (delaunay_2d(&points), delaunay_2d(&shuffled)) {
            (Ok(a), Ok(b)) => prop_assert_eq!(geometric_triangles(&a), geometric_triangles(&b)),
            (Err(_), Err(_)) => {}
            (a, b) => panic!("one order failed and the other did not: {:?} / {:?}", a.err(), b.err()),
        }
    }

    #[test]
    fn locate_finds_the_triangle_containing_a_point(
        points in general_points(),
        queries in prop::collection::vec((-0.2..1.2f64, -0.2..1.2f64), 1..30),
        hint in any::<u32>(),
    ) {
        let Some(t) = check(&points) else { return Ok(()) };
        let pts = t.points();
        for (x, y) in queries {
            let q = [x, y];
            match t.locate(q, hint) {
                Location2::Triangle(tr) | Location2::Edge { triangle: tr, .. } => {
                    let [a, b, c] = t.triangles()[tr as usize].map(|v| &pts[v as usize]);
                    prop_assert!(exact_orient2d(a, b, &q) >= 0);
                    prop_assert!(exact_orient2d(b, c, &q) >= 0);
                    prop_assert!(exact_orient2d(c, a, &q) >= 0);
                }
                Location2::Vertex { vertex, .. } => prop_assert_eq!(pts[vertex as usize], q),
                Location2::Outside { triangle, edge } => {
                    let tri = t.triangles()[triangle as usize];
                    prop_assert_eq!(t.neighbors()[triangle as usize][edge as usize], NO_NEIGHBOR);
                    let k = edge as usize;
                    let a = &pts[tri[(k + 1) % 3] as usize];
                    let b = &pts[tri[(k + 2) % 3] as usize];
                    prop_assert_eq!(exact_orient2d(a, b, &q), -1);
                }
            }
        }
    }
}

#[test]
fn locate_reports_vertices_and_edges_exactly() {
    let t = delaunay_2d(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]).unwrap();
    for (i, p) in t.points().iter().enumerate() {
        match t.locate(*p, 0) {
            Location2::Vertex { vertex, .. } => assert_eq!(vertex, i as u32),
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(t.locate([1.0, 0.0], 0), Location2::Edge { .. }));
    assert!(matches!(t.locate([0.5, 0.25], 0), Location2::Triangle(_)));
    assert!(matches!(
        t.locate([-1.0, 1.0], 1),
        Location2::Outside { .. }
    ));
}

#[test]
fn bad_inputs_give_typed_errors() {
    assert!(matches!(
        delaunay_2d(&[]),
        Err(Error::TooFewPoints { distinct: 0, .. })
    ));
    assert!(matches!(
        delaunay_2d(&[[1.0, 1.0], [1.0, 1.0], [2.0, 2.0]]),
        Err(Error::TooFewPoints { distinct: 2, .. })
    ));
    let line: Vec<[f64; 2]> = (0..1000)
        .map(|i| [f64::from(i), 2.0 * f64::from(i) + 1.0])
        .collect();
    let err = delaunay_2d(&line).unwrap_err();
    assert!(matches!(err, Error::Degenerate { distinct: 1000, .. }));
    assert!(err.to_string().contains("line"), "{err}");
    let err = delaunay_2d(&[[0.0, 0.0], [1.0, f64::NAN], [0.0, 1.0]]).unwrap_err();
    assert!(matches!(
        err,
        Error::NonFinite {
            index: 1,
            axis: 1,
            ..
        }
    ));
    assert!(err.to_string().contains("point 1"), "{err}");
    assert!(matches!(
        delaunay_2d(&[[0.0, 0.0], [f64::INFINITY, 0.0], [0.0, 1.0]]),
        Err(Error::NonFinite {
            index: 1,
            axis: 0,
            ..
        })
    ));
    assert!(matches!(
        delaunay_2d(&[[0.0, 0.0], [1e300, 0.0], [0.0, 1.0]]),
        Err(Error::OutOfRange { index: 1, .. })
    ));
}

/// Lattice points on a circle: x² + y² = r² with r = 5·13·17·29·37·41, built from Gaussian
/// integer factors, so every point is exactly cocircular with every other.
fn cocircular_lattice_points() -> Vec<[f64; 2]> {
    let factors: [(i128, i128); 6] = [(2, 1), (3, 2), (4, 1), (5, 2), (6, 1), (5, 4)];
    let mut points = vec![(1i128, 0i128)];
    for (a, b) in factors {
        // Each prime p = (a+bi)(a-bi) appears squared in r²: choose π², ππ̄ = p, or π̄².
        let choices = [
            (a * a - b * b, 2 * a * b),
            (a * a + b * b, 0),
            (a * a - b * b, -2 * a * b),
        ];
        let mut next = Vec::new();
        for &(x, y) in &points {
            for &(c, d) in &choices {
                next.push((x * c - y * d, x * d + y * c));
            }
        }
        points = next;
    }
    let mut out = Vec::new();
    for (x, y) in points {
        for (u, v) in [(x, y), (-y, x), (-x, -y), (y, -x)] {
            out.push([u as f64, v as f64]);
        }
    }
    out
}

#[test]
fn thousands_of_exactly_cocircular_points() {
    let pts = cocircular_lattice_points();
    let r2 = pts[0][0] * pts[0][0] + pts[0][1] * pts[0][1];
    assert!(pts.iter().all(|p| p[0] * p[0] + p[1] * p[1] == r2));
    let t = delaunay_2d(&pts).unwrap();
    t.validate().unwrap();
    let distinct = distinct_count(&pts);
    assert!(distinct > 2000, "{distinct}");
    // Convex position: every distinct point is on the hull, and T = V - 2.
    assert_eq!(t.hull().len(), distinct);
    assert_eq!(t.triangles().len(), distinct - 2);
}

#[test]
fn integer_grid_has_two_triangles_per_cell() {
    let n = 200;
    let grid: Vec<[f64; 2]> = (0..n)
        .flat_map(|i| (0..n).map(move |j| [f64::from(i), f64::from(j)]))
        .collect();
    let t = delaunay_2d(&grid).unwrap();
    t.validate().unwrap();
    assert_eq!(t.triangles().len(), 2 * (n as usize - 1).pow(2));
    // Every triangle is half a unit cell: its area is exactly 1/2.
    for tri in t.triangles() {
        let [a, b, c] = tri.map(|v| t.points()[v as usize]);
        let area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        assert_eq!(area2, 1.0);
    }
}

#[test]
fn same_input_same_output() {
    let pts = common::uniform_2d(5000, 99);
    let a = delaunay_2d(&pts).unwrap();
    let b = delaunay_2d(&pts).unwrap();
    assert_eq!(a.triangles(), b.triangles());
    assert_eq!(a.neighbors(), b.neighbors());
    assert_eq!(a.hull(), b.hull());
}
