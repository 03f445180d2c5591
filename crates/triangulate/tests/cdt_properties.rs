//! Property tests of the constrained Delaunay triangulation.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use finer_triangulate::exact::exact_orient2d;
use finer_triangulate::{ConstrainedTriangulation2, Error, constrained_delaunay_2d};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(96)
}

/// Whether the triangulation has edge `(a, b)` and it is constrained.
fn has_constrained_edge(cdt: &ConstrainedTriangulation2, a: u32, b: u32) -> bool {
    let t = cdt.triangulation();
    t.triangles().iter().enumerate().any(|(i, tri)| {
        (0..3).any(|k| {
            let (u, w) = (tri[(k + 1) % 3], tri[(k + 2) % 3]);
            ((u, w) == (a, b) || (u, w) == (b, a)) && t.is_constrained(i as u32, k)
        })
    })
}

/// Every piece of every segment is a constrained edge, and there are no other constrained edges.
fn check_pieces(cdt: &ConstrainedTriangulation2, segments: &[[u32; 2]]) {
    let t = cdt.triangulation();
    let mut expected = std::collections::BTreeSet::new();
    for (i, s) in segments.iter().enumerate() {
        let chain = cdt.pieces(i);
        assert_eq!(chain.first(), Some(&t.representative(s[0])));
        assert_eq!(chain.last(), Some(&t.representative(s[1])));
        for w in chain.windows(2) {
            assert!(
                has_constrained_edge(cdt, w[0], w[1]),
                "piece {w:?} of segment {i}"
            );
            expected.insert((w[0].min(w[1]), w[0].max(w[1])));
        }
    }
    let mut found = std::collections::BTreeSet::new();
    for (i, tri) in t.triangles().iter().enumerate() {
        for k in 0..3 {
            if t.is_constrained(i as u32, k) {
                let (u, w) = (tri[(k + 1) % 3], tri[(k + 2) % 3]);
                found.insert((u.min(w), u.max(w)));
            }
        }
    }
    assert_eq!(found, expected);
}

fn proper_crossings(points: &[[f64; 2]], segments: &[[u32; 2]]) -> usize {
    let mut n = 0;
    for i in 0..segments.len() {
        for j in i + 1..segments.len() {
            let [a, b] = segments[i].map(|v| &points[v as usize]);
            let [c, d] = segments[j].map(|v| &points[v as usize]);
            let o1 = exact_orient2d(a, b, c);
            let o2 = exact_orient2d(a, b, d);
            let o3 = exact_orient2d(c, d, a);
            let o4 = exact_orient2d(c, d, b);
            if o1 * o2 < 0 && o3 * o4 < 0 {
                n += 1;
            }
        }
    }
    n
}

fn points_and_segments(
    max_points: usize,
    max_segments: usize,
) -> impl Strategy<Value = (Vec<[f64; 2]>, Vec<[u32; 2]>)> {
    prop::collection::vec(
        (0.0..1.0f64, 0.0..1.0f64).prop_map(|(x, y)| [x, y]),
        4..max_points,
    )
    .prop_flat_map(move |pts| {
        let n = pts.len() as u32;
        let segs = prop::collection::vec((0..n, 0..n), 0..max_segments).prop_map(|v| {
            v.into_iter()
                .filter(|(a, b)| a != b)
                .map(|(a, b)| [a, b])
                .collect::<Vec<_>>()
        });
        (Just(pts), segs)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    /// Random crossing segments: valid constrained Delaunay, every crossing found and split.
    #[test]
    fn random_segments(input in points_and_segments(60, 8)) {
        let (points, segments) = input;
        let cdt = match constrained_delaunay_2d(&points, &segments) {
            Ok(c) => c,
            Err(Error::Degenerate { .. } | Error::TooFewPoints { .. }) => return Ok(()),
            Err(Error::BadConstraint { .. }) => {
                // Segments between duplicated points.
                return Ok(());
            }
            Err(e) => panic!("{e}"),
        };
        cdt.triangulation().validate().unwrap();
        check_pieces(&cdt, &segments);
        // Crossings are reported once per crossing pair of segments.
        let mut reported: Vec<[u32; 2]> = cdt.crossings().iter().map(|c| c.segments).collect();
        reported.sort_unstable();
        reported.dedup();
        prop_assert_eq!(reported.len(), proper_crossings(&points, &segments));
        // Each crossing point is near both segments (it is the rounded intersection).
        let pts = cdt.triangulation().points();
        for c in cdt.crossings() {
            let p = pts[c.point as usize];
            for s in c.segments {
                let [a, b] = segments[s as usize].map(|v| points[v as usize]);
                let cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
                let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
                prop_assert!((cross / len).abs() < 1e-9);
            }
        }
    }

    /// Integer points with segments along lines through many of them: collinear overlaps and
    /// vertices exactly on segments, no crossings created by rounding.
    #[test]
    fn grid_segments(
        pts in prop::collection::vec((0i32..6, 0i32..6), 6..60),
        segs in prop::collection::vec((0usize..60, 0usize..60), 0..10),
    ) {
        let points: Vec<[f64; 2]> = pts.iter().map(|&(x, y)| [f64::from(x), f64::from(y)]).collect();
        let n = points.len();
        let segments: Vec<[u32; 2]> = segs
            .into_iter()
            .map(|(a, b)| [(a % n) as u32, (b % n) as u32])
            .filter(|[a, b]| points[*a as usize] != points[*b as usize])
            .collect();
        let cdt = match constrained_delaunay_2d(&points, &segments) {
            Ok(c) => c,
            Err(Error::Degenerate { .. } | Error::TooFewPoints { .. }) => return Ok(()),
            Err(e) => panic!("{e}"),
        };
        cdt.triangulation().validate().unwrap();
        check_pieces(&cdt, &segments);
        // Pieces without crossings lie exactly on their segment.
        let pts = cdt.triangulation().points();
        for (i, s) in segments.iter().enumerate() {
            let [a, b] = s.map(|v| pts[v as usize]);
            for &v in cdt.pieces(i) {
                let is_crossing = cdt.crossings().iter().any(|c| c.point == v);
                if !is_crossing {
                    prop_assert_eq!(exact_orient2d(&a, &b, &pts[v as usize]), 0);
                }
            }
        }
    }
}

#[test]
fn polygon_boundary_is_kept() {
    // A star-shaped (concave) polygon whose edges are mostly not Delaunay edges of its vertices.
    let n = 40;
    let points: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
            let r = if i % 2 == 0 { 1.0 } else { 0.25 };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let segments: Vec<[u32; 2]> = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
    let cdt = constrained_delaunay_2d(&points, &segments).unwrap();
    cdt.triangulation().validate().unwrap();
    check_pieces(&cdt, &segments);
    assert!(cdt.crossings().is_empty());
    for i in 0..segments.len() {
        assert_eq!(cdt.pieces(i).len(), 2);
    }
}

#[test]
fn crossing_segments_are_split_and_reported() {
    let points = [
        [0.0, 0.0],
        [2.0, 2.0],
        [0.0, 2.0],
        [2.0, 0.0],
        [1.0, 3.0],
        [1.0, -1.0],
    ];
    // The two diagonals and a vertical line cross at (1, 1).
    let segments = [[0, 1], [2, 3], [4, 5]];
    let cdt = constrained_delaunay_2d(&points, &segments).unwrap();
    cdt.triangulation().validate().unwrap();
    check_pieces(&cdt, &segments);
    let pts = cdt.triangulation().points();
    assert_eq!(pts.len(), 7, "one new point at the common crossing");
    assert_eq!(pts[6], [1.0, 1.0]);
    for i in 0..3 {
        assert_eq!(cdt.pieces(i).len(), 3);
        assert_eq!(cdt.pieces(i)[1], 6);
    }
    let mut pairs: Vec<[u32; 2]> = cdt.crossings().iter().map(|c| c.segments).collect();
    pairs.sort_unstable();
    pairs.dedup();
    assert_eq!(pairs, vec![[0, 1], [0, 2], [1, 2]]);
}

#[test]
fn bad_constraints_are_errors() {
    let points = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 1.0]];
    let err = constrained_delaunay_2d(&points, &[[0, 7]]).unwrap_err();
    assert!(
        matches!(err, Error::BadConstraint { index: 0, b: 7, .. }),
        "{err}"
    );
    let err = constrained_delaunay_2d(&points, &[[0, 1], [2, 3]]).unwrap_err();
    assert!(
        matches!(err, Error::BadConstraint { index: 1, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("same point"));
}

/// Fuzzer find: a rounded crossing point of two segments landed outside the convex hull, and
/// legalizing after its insertion looked up the hull edges to the ghost vertex (index out of
/// bounds).
#[test]
fn regression_crossing_point_outside_the_hull() {
    let points: Vec<[f64; 2]> = vec![
        [1.393796574908164e42, 4.699999999999999],
        [7.174648137343064e-43, 1.2000000000000002],
        [0.2, -10.700000000000001],
        [0.0, 1.0],
        [0.0, 0.4],
        [1.2000000000000002, 1.1],
        [1.5, 7.174648137343064e-43],
        [0.30000000000000004, -2.1999999999999993],
        [0.2, 4.699999999999999],
        [7.174648137343064e-43, 0.30000000000000004],
        [1.393796574908164e42, 0.1],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 0.0],
        [0.0, 1.393796574908164e42],
        [0.0, 7.174648137343064e-43],
        [1.3, 1.393796574908164e42],
        [0.6000000000000001, 0.0],
        [0.2, -8.7],
        [0.0, 0.0],
        [1.0, 0.5],
        [0.1, 0.5],
        [1.3, 0.8],
        [-1.0, 1.0],
        [0.1, 0.0],
    ];
    let segments = [
        [16, 10],
        [3, 1],
        [0, 20],
        [7, 17],
        [18, 8],
        [15, 18],
        [19, 8],
        [2, 0],
    ];
    let cdt = constrained_delaunay_2d(&points, &segments).unwrap();
    cdt.triangulation().validate().unwrap();
    check_pieces(&cdt, &segments);
}

/// Fuzzer find: with coordinates from 1e-43 to 1e42 the rounded crossing points bend a long
/// segment's pieces so far that its chain looped back through its own start vertex, leaving a
/// piece that was not a constrained edge. Such input must give a valid result or the typed
/// `TangledConstraints` error, never a wrong triangulation.
#[test]
fn regression_pieces_bent_into_a_loop() {
    let points: Vec<[f64; 2]> = vec![
        [1.2000000000000002, 5.68515625],
        [1.0, 0.0],
        [0.4, 1.2000000000000002],
        [1.1, 1.5],
        [7.174648137343064e-43, 0.30000000000000004],
        [1.393796574908164e42, 25.599609375],
        [-12.8, 0.0],
        [0.0, 7.174648137343064e-43],
        [1.3, 1.393796574908164e42],
        [0.0, 0.30000000000000004],
        [0.2, 0.000390625],
        [1.0, 1.5],
    ];
    let segments = [[7, 8], [5, 9], [11, 6], [9, 3], [0, 4], [10, 3], [2, 1]];
    match constrained_delaunay_2d(&points, &segments) {
        Ok(cdt) => {
            cdt.triangulation().validate().unwrap();
            check_pieces(&cdt, &segments);
        }
        Err(e) => assert!(matches!(e, Error::TangledConstraints { .. }), "{e}"),
    }
}

/// Fuzzer find: crossings of segments among points spread from 1e-43 to 1e42 were rounded to
/// points with coordinates like 1e-127, below the range where the predicates are exact; an
/// inexact in-circle test then left an unconstrained edge that was not (perturbed) Delaunay.
/// Such coordinates are now rounded to zero.
#[test]
fn regression_extreme_spread_stays_delaunay() {
    let points: Vec<[f64; 2]> = vec![
        [1.393796574908164e42, 4.699999999999999],
        [0.0, -1.0],
        [0.0, 7.174648137343064e-43],
        [1.393796574908164e42, 7.174648137343064e-43],
        [7.174648137343064e-43, 0.30000000000000004],
        [1.393796574908164e42, 0.1],
        [0.0, 0.0],
        [0.0, 7.174648137343064e-43],
        [1.3, 7.174648137343064e-43],
        [0.2, -8.7],
        [0.5, 1.3],
        [1.0, 1.4000000000000001],
    ];
    let segments = [
        [6, 3],
        [6, 5],
        [0, 9],
        [7, 10],
        [2, 8],
        [4, 11],
        [4, 1],
        [9, 11],
        [9, 4],
    ];
    for k in 1..=segments.len() {
        match constrained_delaunay_2d(&points, &segments[..k]) {
            Ok(cdt) => {
                let t = cdt.triangulation();
                t.validate().unwrap();
                check_pieces(&cdt, &segments[..k]);
                for p in t.points() {
                    for &x in p {
                        assert!(finer_triangulate::predicates::check_coordinate(x).is_ok());
                    }
                }
            }
            Err(e) => assert!(matches!(e, Error::TangledConstraints { .. }), "{e}"),
        }
    }
}

#[test]
fn same_input_same_output() {
    // Crossing segments over random points: the result (arrays, pieces, crossings) must not
    // depend on anything but the input, such as hash-map seeds.
    let points = common::uniform_2d(400, 5);
    let segments: Vec<[u32; 2]> = (0..60u32).map(|i| [i, 399 - i]).collect();
    let a = constrained_delaunay_2d(&points, &segments).unwrap();
    let b = constrained_delaunay_2d(&points, &segments).unwrap();
    assert!(!a.crossings().is_empty());
    assert_eq!(a.triangulation().triangles(), b.triangulation().triangles());
    assert_eq!(a.triangulation().points(), b.triangulation().points());
    assert_eq!(a.crossings(), b.crossings());
    for i in 0..segments.len() {
        assert_eq!(a.pieces(i), b.pieces(i));
    }
}
